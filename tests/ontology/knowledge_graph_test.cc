#include "ontology/knowledge_graph.h"

#include <gtest/gtest.h>

namespace kenning::ontology {
namespace {

Concept MakeConcept(int64_t id, std::string name, std::vector<std::string> aliases = {}) {
  return {id, name, name, std::move(aliases), ConceptKind::kEnvironment, "test", ""};
}

Relation IsA(int64_t id, int64_t from, int64_t to, std::string author = "alice") {
  return {id, from, to, RelationType::kIsA, std::nullopt, std::move(author), ""};
}

// nature(1) <- forest(2) <- pine forest(3); park(4) related_to nature.
KnowledgeGraph SmallGraph() {
  auto graph = KnowledgeGraph::Build(
      {MakeConcept(1, "nature", {"natural"}), MakeConcept(2, "forest", {"woods"}),
       MakeConcept(3, "pine forest"), MakeConcept(4, "park")},
      {IsA(10, 2, 1, "alice"),
       IsA(11, 3, 2, "bob"),
       {12, 4, 1, RelationType::kRelatedTo, 0.5, "carol", ""}});
  EXPECT_TRUE(graph.ok()) << graph.status().ToString();
  return *graph;
}

TEST(KnowledgeGraphTest, AncestorsCarryPathAndAuthors) {
  KnowledgeGraph graph = SmallGraph();
  std::vector<Ancestor> ancestors = graph.Ancestors(3);
  ASSERT_EQ(ancestors.size(), 2u);
  EXPECT_EQ(ancestors[0].concept_id, 2);
  ASSERT_EQ(ancestors[0].path.size(), 1u);
  EXPECT_EQ(ancestors[0].path[0].author, "bob");
  EXPECT_EQ(ancestors[1].concept_id, 1);
  ASSERT_EQ(ancestors[1].path.size(), 2u);
  EXPECT_EQ(ancestors[1].path[0].id, 11);
  EXPECT_EQ(ancestors[1].path[1].id, 10);
  EXPECT_EQ(graph.DescribePath(ancestors[1].path),
            "pine forest is_a forest (bob) is_a nature (alice)");
  // related_to is not a taxonomy edge.
  EXPECT_TRUE(graph.Ancestors(4).empty());
  EXPECT_EQ(graph.RelatedTo(1).size(), 1u);
}

TEST(KnowledgeGraphTest, IsAFollowsTransitivePaths) {
  KnowledgeGraph graph = SmallGraph();
  auto path = graph.IsA(3, 1);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->size(), 2u);
  EXPECT_TRUE(graph.IsA(1, 1).has_value());
  EXPECT_TRUE(graph.IsA(1, 1)->empty());
  EXPECT_FALSE(graph.IsA(1, 3).has_value());
  EXPECT_FALSE(graph.IsA(4, 1).has_value());
}

TEST(KnowledgeGraphTest, RejectsCycleNamingThePath) {
  KnowledgeGraph graph = SmallGraph();
  Status status = graph.CheckRelation({1, 3, RelationType::kIsA, std::nullopt});
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("nature is_a pine forest is_a forest is_a nature"),
            std::string::npos)
      << status.message();
  // A self-loop is a cycle of length one.
  EXPECT_EQ(graph.CheckRelation({2, 2, RelationType::kIsA, std::nullopt}).code(),
            StatusCode::kInvalidArgument);
  // related_to may go "backwards": it is not a taxonomy.
  EXPECT_TRUE(graph.CheckRelation({1, 3, RelationType::kRelatedTo, std::nullopt}).ok());
}

TEST(KnowledgeGraphTest, RejectsDuplicatesAndUnknownConcepts) {
  KnowledgeGraph graph = SmallGraph();
  EXPECT_EQ(graph.CheckRelation({2, 1, RelationType::kIsA, std::nullopt}).code(),
            StatusCode::kConflict);
  // related_to is symmetric: the mirrored edge is a duplicate.
  EXPECT_EQ(graph.CheckRelation({1, 4, RelationType::kRelatedTo, std::nullopt}).code(),
            StatusCode::kConflict);
  EXPECT_EQ(graph.CheckRelation({2, 99, RelationType::kIsA, std::nullopt}).code(),
            StatusCode::kNotFound);
  EXPECT_EQ(graph.CheckRelation({4, 2, RelationType::kIsA, 1.5}).code(),
            StatusCode::kInvalidArgument);
  // Names and aliases are unique, case-insensitively.
  EXPECT_EQ(graph.CheckConcept({"Forest", "", {}, ConceptKind::kEnvironment}).code(),
            StatusCode::kConflict);
  EXPECT_EQ(graph.CheckConcept({"jungle", "", {"WOODS"}, ConceptKind::kEnvironment}).code(),
            StatusCode::kConflict);
  EXPECT_EQ(graph.CheckConcept({"  ", "", {}, ConceptKind::kEnvironment}).code(),
            StatusCode::kInvalidArgument);
  EXPECT_TRUE(graph.CheckConcept({"forest", "", {"woods"}, ConceptKind::kEnvironment}, 2).ok());
}

// A concept with id 0 was once taken for "no concept": its names did not
// count against the others' ("outside" and "Outside" both accepted), and the
// store renumbered it, so its own export would not import.
TEST(KnowledgeGraphTest, RejectsConceptIdsBelowOne) {
  auto zero = KnowledgeGraph::Build(
      {MakeConcept(0, "outdoor", {"outside"}), MakeConcept(3, "beach", {"Outside"})}, {});
  EXPECT_EQ(zero.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(zero.status().message().find("'outdoor' has id 0"), std::string::npos)
      << zero.status().message();
  EXPECT_EQ(KnowledgeGraph::Build({MakeConcept(-2, "beach")}, {}).status().code(),
            StatusCode::kInvalidArgument);
  auto renumbered = KnowledgeGraph::Build(
      {MakeConcept(1, "outdoor", {"outside"}), MakeConcept(3, "beach", {"Outside"})}, {});
  EXPECT_EQ(renumbered.status().code(), StatusCode::kConflict);
}

TEST(KnowledgeGraphTest, ResolvesHowExpertsWriteConcepts) {
  KnowledgeGraph graph = SmallGraph();
  ASSERT_NE(graph.Resolve("nature environments"), nullptr);
  EXPECT_EQ(graph.Resolve("nature environments")->id, 1);
  EXPECT_EQ(graph.Resolve("Forests")->id, 2);
  EXPECT_EQ(graph.Resolve("natural areas")->id, 1);
  EXPECT_EQ(graph.Resolve("the woods"), nullptr);
  EXPECT_EQ(graph.Resolve("parks")->id, 4);
  EXPECT_EQ(graph.Resolve("offices"), nullptr);
}

}  // namespace
}  // namespace kenning::ontology
