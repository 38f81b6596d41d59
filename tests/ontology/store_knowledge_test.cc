#include <gtest/gtest.h>

#include <functional>

#include "ontology/knowledge_json.h"
#include "tests/ontology/store_backends.h"

namespace kenning::ontology {
namespace {

class StoreKnowledgeTest : public StoreTest {};

ConceptDraft Named(std::string name, std::vector<std::string> aliases = {}) {
  return {std::move(name), "", std::move(aliases), ConceptKind::kEnvironment};
}

TEST_P(StoreKnowledgeTest, EnforcesGraphRules) {
  auto store = OpenStore();
  auto nature = store->CreateConcept(Named("nature", {"natural"}), kAlice);
  auto forest = store->CreateConcept(Named("forest"), kAlice);
  auto pine = store->CreateConcept(Named("pine forest"), kAlice);
  ASSERT_TRUE(nature.ok() && forest.ok() && pine.ok());
  EXPECT_EQ(nature->phrase, "nature");  // an empty phrase is the name
  ASSERT_TRUE(store->AddRelation({forest->id, nature->id, RelationType::kIsA, 0.9}, kAlice).ok());
  ASSERT_TRUE(store->AddRelation({pine->id, forest->id, RelationType::kIsA, {}}, kBob).ok());

  auto cycle = store->AddRelation({nature->id, pine->id, RelationType::kIsA, {}}, kBob);
  EXPECT_EQ(cycle.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(cycle.status().message().find("nature is_a pine forest is_a forest is_a nature"),
            std::string::npos);
  EXPECT_EQ(
      store->AddRelation({forest->id, nature->id, RelationType::kIsA, {}}, kBob).status().code(),
      StatusCode::kConflict);
  EXPECT_EQ(store->AddRelation({forest->id, 999, RelationType::kIsA, {}}, kBob).status().code(),
            StatusCode::kNotFound);
  EXPECT_EQ(store->CreateConcept(Named("Natural"), kBob).status().code(), StatusCode::kConflict);
  EXPECT_EQ(store->DeleteConcept(forest->id, kBob).code(), StatusCode::kFailedPrecondition);

  auto graph = store->LoadGraph();
  ASSERT_TRUE(graph.ok());
  EXPECT_EQ(graph->relations().size(), 2u);
  auto path = graph->IsA(pine->id, nature->id);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(graph->DescribePath(*path), "pine forest is_a forest (bob) is_a nature (alice, 0.9)");

  auto renamed = store->UpdateConcept(pine->id, Named("pine woods", {"conifers"}), kBob);
  ASSERT_TRUE(renamed.ok()) << renamed.status().ToString();
  EXPECT_EQ(renamed->created_by, "alice");
  EXPECT_EQ(store->LoadGraph()->Find("conifers")->id, pine->id);
}

// A store holding one of every kind of knowledge, with awkward text.
void FillKnowledge(Store& store) {
  auto nature = store.CreateConcept(Named("nature", {"natural", "wild"}), kAlice);
  auto park = store.CreateConcept({"park", "city park", {}, ConceptKind::kReference}, kBob);
  ASSERT_TRUE(nature.ok() && park.ok());
  ASSERT_TRUE(store.AddRelation({park->id, nature->id, RelationType::kIsA, 0.125}, kBob).ok());
  ASSERT_TRUE(store.AddRelation({nature->id, park->id, RelationType::kRelatedTo, {}}, kBob).ok());
  ASSERT_TRUE(store.CreateSkill("person detection", "find \"people\"\n", kAlice).ok());
  StatementDraft d;
  d.concept_text = "nature environments";
  d.note = "tab\there, caf\xC3\xA9";
  d.weight = 0.1;
  auto s = store.CreateStatement(d, kAlice);
  ASSERT_TRUE(s.ok());
  d.polarity = Polarity::kCompetent;
  d.skill = "person detection";
  d.weight.reset();
  ASSERT_TRUE(store.UpdateStatement(s->id, 1, d, kBob).ok());
  auto second = store.CreateStatement(d, kBob);
  ASSERT_TRUE(second.ok());
  ASSERT_TRUE(store.DeleteStatement(second->id, 1, kBob).ok());
}

TEST_P(StoreKnowledgeTest, JsonRoundTripIsExact) {
  auto a = OpenStore();
  FillKnowledge(*a);
  auto exported = a->ExportKnowledge();
  ASSERT_TRUE(exported.ok());
  EXPECT_EQ(exported->concepts.size(), 2u);
  EXPECT_EQ(exported->relations.size(), 2u);
  EXPECT_EQ(exported->statements.size(), 2u);  // the deleted one is exported too
  EXPECT_EQ(exported->skills.size(), 2u);
  std::string text = KnowledgeToJson(*exported);

  auto parsed = KnowledgeFromJson(text);
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(*parsed, *exported);

  auto b = OpenOtherStore();
  ASSERT_TRUE(b->ImportKnowledge(*parsed, ImportMode::kIntoEmpty, kAlice).ok());
  auto again = b->ExportKnowledge();
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, *exported);
  EXPECT_EQ(KnowledgeToJson(*again), text);

  // Importing over existing knowledge needs replace.
  EXPECT_EQ(b->ImportKnowledge(*parsed, ImportMode::kIntoEmpty, kAlice).code(),
            StatusCode::kFailedPrecondition);
  ASSERT_TRUE(b->ImportKnowledge(*parsed, ImportMode::kReplace, kAlice).ok());
  EXPECT_EQ(KnowledgeToJson(*b->ExportKnowledge()), text);
  EXPECT_TRUE(b->VerifyAudit()->ok);
}

TEST_P(StoreKnowledgeTest, ReadsAHandWrittenVersionOneFile) {
  auto k = ReadKnowledgeFile(std::filesystem::path(KENNING_TEST_DATA) / "ontology" /
                             "knowledge_v1.json");
  ASSERT_TRUE(k.ok()) << k.status().ToString();
  ASSERT_EQ(k->concepts.size(), 3u);
  EXPECT_EQ(k->concepts[0].aliases, (std::vector<std::string>{"natural", "wild"}));
  EXPECT_EQ(k->concepts[1].kind, ConceptKind::kReference);
  ASSERT_EQ(k->relations.size(), 2u);
  EXPECT_FALSE(k->relations[0].weight.has_value());
  EXPECT_EQ(k->relations[1].weight, 0.8);
  ASSERT_EQ(k->statements.size(), 1u);
  EXPECT_EQ(k->statements[0].polarity, Polarity::kNotCompetent);
  EXPECT_EQ(k->statements[0].version, 2);

  auto store = OpenStore();
  ASSERT_TRUE(store->ImportKnowledge(*k, ImportMode::kIntoEmpty, kAlice).ok());
  auto graph = store->LoadGraph();
  auto path = graph->IsA(5, 1);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(graph->DescribePath(*path), "park is_a nature (bob, 0.8)");
  // Edits continue from the imported version.
  StatementDraft d;
  d.concept_text = "forests";
  EXPECT_EQ(store->UpdateStatement(4, 1, d, kAlice).status().code(), StatusCode::kConflict);
  EXPECT_EQ(store->UpdateStatement(4, 2, d, kAlice)->version, 3);
  // New rows get ids after the imported ones.
  EXPECT_EQ(store->CreateConcept(Named("desert"), kAlice)->id, 6);
}

// The store keeps a file's ids: a statement with id 0 got a fresh id from
// SQLite while its history row stayed under 0. Ids below 1 and repeated ids
// are refused, naming the section, and the knowledge already there stays.
TEST_P(StoreKnowledgeTest, RefusesIdsBelowOneAndRepeatedIds) {
  auto k = ReadKnowledgeFile(std::filesystem::path(KENNING_TEST_DATA) / "ontology" /
                             "knowledge_v1.json");
  ASSERT_TRUE(k.ok()) << k.status().ToString();
  auto store = OpenStore();
  ASSERT_TRUE(store->ImportKnowledge(*k, ImportMode::kIntoEmpty, kAlice).ok());
  const std::string before = KnowledgeToJson(*store->ExportKnowledge());

  struct Case {
    std::function<void(Knowledge&)> change;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](Knowledge& x) { x.statements[0].id = 0; }, "a statement with id 0; statement ids start"},
      {[](Knowledge& x) { x.skills[1].id = -3; }, "a skill with id -3; skill ids start"},
      {[](Knowledge& x) { x.relations[1].id = 0; }, "a relation with id 0"},
      {[](Knowledge& x) { x.skills[1].id = 1; }, "two skills with id 1"},
      {[](Knowledge& x) { x.statements.push_back(x.statements[0]); }, "two statements with id 4"},
  };
  for (const Case& c : cases) {
    Knowledge changed = *k;
    c.change(changed);
    const Status status = store->ImportKnowledge(changed, ImportMode::kReplace, kAlice);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << c.message;
    EXPECT_NE(status.message().find(c.message), std::string::npos) << status.message();
    EXPECT_EQ(KnowledgeToJson(*store->ExportKnowledge()), before) << c.message;
  }
  EXPECT_TRUE(store->VerifyAudit()->ok);
}

TEST_P(StoreKnowledgeTest, RejectsMistypedHeaderAndIds) {
  // InvalidArgument, not a json::type_error thrown out of the reader (found
  // by knowledge_import_fuzz).
  for (const char* text :
       {R"({"format": 2, "version": 1})", R"({"format": "kenning-knowledge", "version": "1"})",
        R"({"format": null})", R"({"format": "kenning-knowledge"})"}) {
    auto parsed = KnowledgeFromJson(text);
    EXPECT_EQ(parsed.status().code(), StatusCode::kInvalidArgument) << text;
  }
  EXPECT_TRUE(KnowledgeFromJson(R"({"format": "kenning-knowledge", "version": 1})").ok());
  // An id must be an integer: 1e300 was converted to int64_t unchecked (UB).
  auto float_id = KnowledgeFromJson(R"({"format": "kenning-knowledge", "version": 1,
      "skills": [{"id": 1e300, "name": "x", "description": "", "created_by": "a",
                  "created_at": "2024-01-01T00:00:00.000Z"}]})");
  EXPECT_EQ(float_id.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(float_id.status().message().find("'id' must be an integer"), std::string::npos)
      << float_id.status().message();
}

TEST_P(StoreKnowledgeTest, RejectsBadKnowledgeFiles) {
  EXPECT_EQ(KnowledgeFromJson("{").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(KnowledgeFromJson("[]").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(KnowledgeFromJson(R"({"format": "kenning-knowledge", "version": 1,
      "concepts": [{"id": 1, "name": 5}]})")
                .status()
                .code(),
            StatusCode::kInvalidArgument);
  std::string deep = R"({"format": "kenning-knowledge", "version": 1, "x": )" +
                     std::string(10000, '[') + std::string(10000, ']') + "}";
  auto nested = KnowledgeFromJson(deep);
  EXPECT_EQ(nested.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(nested.status().message().find("deeper"), std::string::npos);
  // A graph with a cycle is refused on import, naming the cycle.
  Knowledge cyclic;
  cyclic.concepts = {{1, "a", "a", {}, ConceptKind::kEnvironment, "x", "t"},
                     {2, "b", "b", {}, ConceptKind::kEnvironment, "x", "t"}};
  cyclic.relations = {{1, 1, 2, RelationType::kIsA, {}, "x", "t"},
                      {2, 2, 1, RelationType::kIsA, {}, "x", "t"}};
  auto store = OpenStore();
  Status status = store->ImportKnowledge(cyclic, ImportMode::kIntoEmpty, kAlice);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("b is_a a is_a b"), std::string::npos) << status.message();
}

KENNING_STORE_TESTS(StoreKnowledgeTest);

}  // namespace
}  // namespace kenning::ontology
