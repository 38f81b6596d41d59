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

// forest(1) is_a nature(3) directly with weight 0.3 (stored first, so a
// breadth-first search finds it first) and through woods(2) with 0.9 × 0.9;
// park(4) related_to nature without a weight; camping(5) related_to forest
// with 0.8 (walked backwards from forest).
KnowledgeGraph WeightedGraph() {
  auto graph = KnowledgeGraph::Build(
      {MakeConcept(1, "forest"), MakeConcept(2, "woods"), MakeConcept(3, "nature"),
       MakeConcept(4, "park"), MakeConcept(5, "camping")},
      {{10, 1, 3, RelationType::kIsA, 0.3, "alice", ""},
       {11, 1, 2, RelationType::kIsA, 0.9, "bob", ""},
       {12, 2, 3, RelationType::kIsA, 0.9, "bob", ""},
       {13, 4, 3, RelationType::kRelatedTo, std::nullopt, "carol", ""},
       {14, 5, 1, RelationType::kRelatedTo, 0.8, "dave", ""}});
  EXPECT_TRUE(graph.ok()) << graph.status().ToString();
  return *graph;
}

TEST(KnowledgeGraphTest, BestPathIsTheHeaviestNotTheFirstFound) {
  KnowledgeGraph graph = WeightedGraph();
  ASSERT_EQ(graph.IsA(1, 3)->size(), 1u);  // the shortest path: 0.3
  auto best = graph.BestPath(1, 3);
  ASSERT_TRUE(best.has_value());
  EXPECT_DOUBLE_EQ(best->weight, 0.9 * 0.9);  // 0.81 > 0.3
  ASSERT_EQ(best->path.size(), 2u);
  EXPECT_EQ(best->path[0].id, 11);
  EXPECT_EQ(best->path[1].id, 12);
  EXPECT_EQ(graph.DescribePath(best->path), "forest is_a woods (bob, 0.9) is_a nature (bob, 0.9)");
}

TEST(KnowledgeGraphTest, RelatedToIsAWeakerSymmetricEdge) {
  KnowledgeGraph graph = WeightedGraph();
  auto park = graph.BestPath(4, 3);  // no weight given: kRelatedToWeight
  ASSERT_TRUE(park.has_value());
  EXPECT_DOUBLE_EQ(park->weight, 0.5);
  EXPECT_EQ(graph.DescribePath(park->path), "park related_to nature (carol, 0.5)");
  auto back = graph.BestPath(3, 4);  // either way
  ASSERT_TRUE(back.has_value());
  EXPECT_DOUBLE_EQ(back->weight, 0.5);
  EXPECT_EQ(graph.DescribePath(back->path), "nature related_to park (carol, 0.5)");
  // Walked backwards, the edge keeps its id and is shown in walking order.
  auto camping = graph.BestPath(1, 5);
  ASSERT_TRUE(camping.has_value());
  EXPECT_DOUBLE_EQ(camping->weight, 0.8);
  EXPECT_EQ(camping->path[0].id, 14);
  EXPECT_EQ(camping->path[0].from, 1);
  EXPECT_EQ(camping->path[0].to, 5);
  // Weights multiply along a path: forest is_a woods is_a nature related_to
  // park, 0.9 × 0.9 × 0.5.
  EXPECT_DOUBLE_EQ(graph.BestPath(1, 4)->weight, 0.9 * 0.9 * 0.5);
  // is_a is never walked downwards: nature is not a kind of forest.
  EXPECT_FALSE(graph.BestPath(3, 2).has_value());
  EXPECT_DOUBLE_EQ(graph.BestPath(2, 2)->weight, 1.0);
  EXPECT_TRUE(graph.BestPath(2, 2)->path.empty());
}

TEST(KnowledgeGraphTest, ZeroWeightEdgesLeadNowhere) {
  auto graph = KnowledgeGraph::Build({MakeConcept(1, "a"), MakeConcept(2, "b")},
                                     {{10, 1, 2, RelationType::kIsA, 0.0, "alice", ""}});
  ASSERT_TRUE(graph.ok());
  EXPECT_FALSE(graph->BestPath(1, 2).has_value());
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
