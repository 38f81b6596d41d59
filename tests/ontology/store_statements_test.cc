#include <gtest/gtest.h>

#include "tests/ontology/store_backends.h"

namespace kenning::ontology {
namespace {

class StoreStatementsTest : public StoreTest {};

StatementDraft Draft(Polarity polarity, std::string concept_text, std::string skill = "") {
  StatementDraft d;
  d.polarity = polarity;
  d.concept_text = std::move(concept_text);
  d.skill = std::move(skill);
  return d;
}

TEST_P(StoreStatementsTest, CreateStartsAtVersionOneInTheDefaultSkill) {
  auto store = OpenStore();
  auto s = store->CreateStatement(Draft(Polarity::kNotCompetent, "nature environments"), kAlice);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->version, 1);
  EXPECT_EQ(s->skill, "default");
  EXPECT_EQ(s->author, "alice");
  EXPECT_EQ(s->concept_text, "nature environments");
  auto read = store->GetStatement(s->id);
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(*read, *s);
}

TEST_P(StoreStatementsTest, StaleVersionIsConflictAndChangesNothing) {
  auto store = OpenStore();
  auto s = store->CreateStatement(Draft(Polarity::kNotCompetent, "nature"), kAlice);
  ASSERT_TRUE(s.ok());
  // Alice and Bob both read version 1; Alice saves first.
  auto alice = store->UpdateStatement(s->id, 1, Draft(Polarity::kNotCompetent, "forests"), kAlice);
  ASSERT_TRUE(alice.ok()) << alice.status().ToString();
  EXPECT_EQ(alice->version, 2);
  auto bob = store->UpdateStatement(s->id, 1, Draft(Polarity::kCompetent, "nature"), kBob);
  ASSERT_FALSE(bob.ok());
  EXPECT_EQ(bob.status().code(), StatusCode::kConflict);
  EXPECT_NE(bob.status().message().find("version 2, not 1"), std::string::npos)
      << bob.status().message();
  auto current = store->GetStatement(s->id);
  ASSERT_TRUE(current.ok());
  EXPECT_EQ(current->version, 2);
  EXPECT_EQ(current->concept_text, "forests");
  EXPECT_EQ(current->polarity, Polarity::kNotCompetent);
  EXPECT_EQ(current->updated_by, "alice");
  // A stale delete is refused the same way.
  EXPECT_EQ(store->DeleteStatement(s->id, 1, kBob).status().code(), StatusCode::kConflict);
  // The refused edits are in the audit trail with outcome "conflict".
  int conflicts = 0;
  ASSERT_TRUE(store
                  ->QueryAudit({.actor = "bob"},
                               [&](const AuditRecord& r) {
                                 conflicts += r.outcome == "conflict";
                                 return true;
                               })
                  .ok());
  EXPECT_EQ(conflicts, 2);
}

TEST_P(StoreStatementsTest, SoftDeleteKeepsHistory) {
  auto store = OpenStore();
  auto s = store->CreateStatement(Draft(Polarity::kNotCompetent, "nature"), kAlice);
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(store->UpdateStatement(s->id, 1, Draft(Polarity::kCompetent, "nature"), kBob).ok());
  auto deleted = store->DeleteStatement(s->id, 2, kAlice);
  ASSERT_TRUE(deleted.ok()) << deleted.status().ToString();
  EXPECT_TRUE(deleted->deleted);
  EXPECT_EQ(deleted->version, 3);

  auto active = store->ListStatements({});
  ASSERT_TRUE(active.ok());
  EXPECT_TRUE(active->empty());
  auto all = store->ListStatements({.include_deleted = true});
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 1u);
  EXPECT_TRUE(all->front().deleted);

  auto history = store->StatementHistory(s->id);
  ASSERT_TRUE(history.ok());
  ASSERT_EQ(history->size(), 3u);
  EXPECT_EQ((*history)[0].polarity, Polarity::kNotCompetent);
  EXPECT_EQ((*history)[1].polarity, Polarity::kCompetent);
  EXPECT_EQ((*history)[1].updated_by, "bob");
  EXPECT_TRUE((*history)[2].deleted);
  EXPECT_EQ((*history)[2].version, 3);
  // A deleted statement cannot be edited further.
  EXPECT_EQ(
      store->UpdateStatement(s->id, 3, Draft(Polarity::kCompetent, "x"), kAlice).status().code(),
      StatusCode::kFailedPrecondition);
}

TEST_P(StoreStatementsTest, StatementsAreScopedBySkill) {
  auto store = OpenStore();
  ASSERT_TRUE(store->CreateStatement(Draft(Polarity::kNotCompetent, "nature"), kAlice).ok());
  ASSERT_TRUE(
      store->CreateStatement(Draft(Polarity::kCompetent, "corridors", "Person Detection"), kAlice)
          .ok());
  auto person = store->ListStatements({.skill = "person detection"});
  ASSERT_TRUE(person.ok());
  ASSERT_EQ(person->size(), 1u);
  EXPECT_EQ(person->front().concept_text, "corridors");
  // Naming a new skill created it.
  auto skills = store->ListSkills();
  ASSERT_TRUE(skills.ok());
  ASSERT_EQ(skills->size(), 2u);
  EXPECT_EQ((*skills)[0].name, "default");
  EXPECT_EQ((*skills)[1].name, "person detection");
  EXPECT_EQ(store->CreateSkill("PERSON detection", "", kAlice).status().code(),
            StatusCode::kConflict);
}

TEST_P(StoreStatementsTest, RejectsBadDrafts) {
  auto store = OpenStore();
  EXPECT_EQ(store->CreateStatement(Draft(Polarity::kCompetent, "  "), kAlice).status().code(),
            StatusCode::kInvalidArgument);
  StatementDraft heavy = Draft(Polarity::kCompetent, "nature");
  heavy.weight = 2.0;
  EXPECT_EQ(store->CreateStatement(heavy, kAlice).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(
      store->CreateStatement(Draft(Polarity::kCompetent, "nature"), {"", "expert"}).status().code(),
      StatusCode::kInvalidArgument);
  EXPECT_EQ(store->GetStatement(42).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store->UpdateStatement(42, 1, Draft(Polarity::kCompetent, "x"), kAlice).status().code(),
            StatusCode::kNotFound);
}

KENNING_STORE_TESTS(StoreStatementsTest);

}  // namespace
}  // namespace kenning::ontology
