// The one rule for skill names in the store (ontology/skill.h): folded on the
// way in, folded when read from older rows, the same for skills, statements
// and imported knowledge; and prompts counted without loading them.
#include <gtest/gtest.h>

#include "ontology/skill.h"
#include "tests/ontology/raw_db.h"
#include "tests/ontology/temp_dir.h"

namespace kenning::ontology {
namespace {

std::vector<std::string> Names(SqliteStore& store) {
  auto skills = store.ListSkills();
  EXPECT_TRUE(skills.ok()) << skills.status().ToString();
  std::vector<std::string> out;
  for (const Skill& s : *skills) out.push_back(s.name);
  return out;
}

TEST(SkillNamesTest, TheRuleFoldsCaseAndWhiteSpaceAndBoundsTheName) {
  EXPECT_EQ(*SkillName("  Person \t Detection "), "person detection");
  EXPECT_EQ(*SkillName("CaseTest"), "casetest");
  EXPECT_EQ(SkillName(" \t ").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(SkillName(std::string(128, 'A')).value(), std::string(128, 'a'));
  EXPECT_EQ(SkillName(std::string(129, 'a')).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(SkillName("a\x01"
                      "b")
                .status()
                .code(),
            StatusCode::kInvalidArgument);
}

TEST(SkillNamesTest, CreateStoresTheFoldedNameAndGetFindsAnySpelling) {
  TempDir dir;
  auto store = OpenStore(dir.path());
  auto created = store->CreateSkill("CaseTest", "a test", kAlice);
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  EXPECT_EQ(created->name, "casetest");
  EXPECT_EQ(store->CreateSkill("CASETEST", "", kBob).status().code(), StatusCode::kConflict);
  for (const char* spelling : {"casetest", "CaseTest", " CASETEST "}) {
    auto got = store->GetSkill(spelling);
    ASSERT_TRUE(got.ok()) << spelling;
    EXPECT_EQ(got->id, created->id) << spelling;
  }
  auto missing = store->GetSkill("never-created");
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("POST /v1/skills"), std::string::npos);
  EXPECT_EQ(Names(*store), (std::vector<std::string>{"default", "casetest"}));
}

TEST(SkillNamesTest, ARowStoredBeforeTheRuleIsReadFolded) {
  TempDir dir;
  OpenStore(dir.path()).reset();  // creates the schema
  {
    RawDb db(dir.path() / "kenning.db");
    db.Exec(
        "INSERT INTO skills (name, description, created_by, created_at) VALUES "
        "('CaseTest', '', 'alice', '2026-01-01T00:00:00.000Z')");
  }
  auto store = OpenStore(dir.path());
  EXPECT_EQ(Names(*store), (std::vector<std::string>{"default", "casetest"}));
  EXPECT_TRUE(store->GetSkill("casetest").ok());
}

TEST(SkillNamesTest, StatementsAndImportedKnowledgeNameSkillsFolded) {
  TempDir dir;
  auto store = OpenStore(dir.path());
  StatementDraft draft;
  draft.polarity = Polarity::kNotCompetent;
  draft.concept_text = "nature";
  draft.skill = "Person Detection";
  auto s = store->CreateStatement(draft, kAlice);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->skill, "person detection");
  draft.skill = std::string(129, 'x');
  EXPECT_EQ(store->CreateStatement(draft, kAlice).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Names(*store), (std::vector<std::string>{"default", "person detection"}));

  Knowledge k;
  k.skills = {{7, "Grasping", "", "alice", "2026-01-01T00:00:00.000Z"}};
  CompetenceStatement imported = *s;
  imported.id = 3;
  imported.skill = "Lane KEEPING";
  k.statements = {imported};
  ASSERT_TRUE(store->ImportKnowledge(k, ImportMode::kReplace, kAlice).ok());
  // By id: the file's skill (7), then the default skill and the statement's
  // skill the file forgot to list, both added.
  EXPECT_EQ(Names(*store), (std::vector<std::string>{"grasping", "default", "lane keeping"}));
  auto statements = store->ListStatements({});
  ASSERT_TRUE(statements.ok());
  ASSERT_EQ(statements->size(), 1u);
  EXPECT_EQ(statements->front().skill, "lane keeping");

  k.skills[0].name = " ";
  EXPECT_EQ(store->ImportKnowledge(k, ImportMode::kReplace, kAlice).code(),
            StatusCode::kInvalidArgument);
}

TEST(SkillNamesTest, PendingPromptsAreCountedInTheStore) {
  TempDir dir;
  auto store = OpenStore(dir.path());
  EXPECT_EQ(*store->CountPrompts(PromptStatus::kPending), 0);
  PromptDraft d;
  d.robot = "r1";
  d.embedding = {0.5f, 0.5f};
  d.embedder = "toy";
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(store->CreatePrompt(d, kAlice).ok());
  auto first = store->ListPrompts({});
  ASSERT_TRUE(first.ok() && !first->empty());
  ASSERT_TRUE(store->AnswerPrompt(first->back().id, {true, ""}, kAlice).ok());
  EXPECT_EQ(*store->CountPrompts(PromptStatus::kPending), 2);
  EXPECT_EQ(*store->CountPrompts(PromptStatus::kAnswered), 1);
}

}  // namespace
}  // namespace kenning::ontology
