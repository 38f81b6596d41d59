// CA-expert statements scored as sets of environments: a concept the
// knowledge graph defines (weights from its best paths, related_to included),
// and word similarity calibrated into weights; their explanations add up.
#include <gtest/gtest.h>

#include <cmath>

#include "reasoning/ca_expert.h"
#include "reasoning/statement_compiler.h"
#include "wordvec/word_vectors.h"

namespace kenning::reasoning {
namespace {

search::Vector V2(float x, float y) { return (search::Vector(2) << x, y).finished(); }

const std::vector<std::string> kEnvs = {"office", "park", "forest"};

// Word vectors at cosines 0, 0.6 and 0.8 with the concept (1, 0).
search::Matrix EnvWords() {
  return (search::Matrix(3, 2) << 0, 1, 0.6f, 0.8f, 0.8f, 0.6f).finished();
}

TEST(CaExpertSetsTest, AGraphConceptsExplanationMultipliesToItsProbability) {
  ExpertStatement nature{1, false, "not competent in nature", "nature", V2(1, 0), {}};
  nature.graph[0] = {0.0, "office is not under nature in the knowledge graph"};
  nature.graph[1] = {0.5, "park related_to nature (alice, 0.5)"};
  nature.graph[2] = {1.0, "forest is_a nature (kenning)"};
  auto model = ExpertModel::Build(EnvWords(), kEnvs, {nature}, DefaultMethod());
  ASSERT_TRUE(model.ok());
  // Membership 0.2 office, 0.3 park, 0.5 forest: p = 0.3·0.5 + 0.5·1 = 0.65,
  // in nature's environments 0.3 + 0.5 = 0.8, their weight 0.65 / 0.8.
  ExpertResult r = model->Assess({0.1, 0.1, 0.8}, 3, {0.2, 0.3, 0.5});
  EXPECT_NEAR(r.p_incompetent, 0.65, 1e-12);
  const ExpertEvidence& e = r.explanation;
  EXPECT_EQ(e.rule, "sum");
  EXPECT_NEAR(e.p, 0.65, 1e-12);
  EXPECT_NEAR(e.visual, 0.8, 1e-12);
  EXPECT_NEAR(e.semantic, 0.8125, 1e-12);
  EXPECT_NEAR(e.visual * e.semantic, e.p, 1e-12);
  EXPECT_EQ(e.environment, "forest");
  EXPECT_EQ(e.path, "forest is_a nature (kenning)");
  ASSERT_EQ(e.terms.size(), 2u);  // office's weight is 0
  EXPECT_EQ(e.terms[0].environment, "forest");
  EXPECT_NEAR(e.terms[0].visual * e.terms[0].semantic, 0.5, 1e-12);
  EXPECT_EQ(e.terms[1].environment, "park");
  EXPECT_NEAR(e.terms[1].visual * e.terms[1].semantic, 0.15, 1e-12);
  EXPECT_TRUE(r.applies);
}

TEST(CaExpertSetsTest, ThePapersMaxExplainsWithTheProductToo) {
  ExpertStatement nature{1, false, "not competent in nature", "nature", V2(1, 0), {}};
  MethodConfig method = DefaultMethod();
  method.word_calibration.enabled = false;
  auto model = ExpertModel::Build(EnvWords(), kEnvs, {nature}, method);
  ASSERT_TRUE(model.ok());
  // v × s = 0, 0.3·0.6, 0.5·0.8: forest, 0.4.
  ExpertResult r = model->Assess({0.2, 0.3, 0.5}, 3, {0.2, 0.3, 0.5});
  EXPECT_EQ(r.explanation.rule, "max");
  EXPECT_EQ(r.explanation.environment, "forest");
  EXPECT_NEAR(r.explanation.p, 0.4, 1e-6);
  EXPECT_NEAR(r.explanation.visual * r.explanation.semantic, r.explanation.p, 1e-12);
  EXPECT_TRUE(r.explanation.terms.empty());
}

TEST(CaExpertSetsTest, CalibratedWordsScoreTheProbabilityOfTheSet) {
  ExpertStatement nature{1, false, "not competent in nature", "nature", V2(1, 0), {}};
  MethodConfig method = DefaultMethod();
  method.word_calibration = {true, 2.0, 0.0, -1.0};
  auto model = ExpertModel::Build(EnvWords(), kEnvs, {nature}, method);
  ASSERT_TRUE(model.ok());
  // Cosines 0, 0.6, 0.8: mean 0.46667, sd 0.33993 (population), so
  // z = -1.37281, 0.39223, 0.98058 and q = σ(2z − 1) = 0.023076, 0.446324,
  // 0.723354. Membership 0.1, 0.2, 0.7: p = 0.597920.
  ExpertResult r = model->Assess({0.1, 0.2, 0.7}, 3, {0.1, 0.2, 0.7});
  EXPECT_NEAR(r.p_incompetent, 0.597920, 1e-5);
  EXPECT_EQ(r.explanation.rule, "sum");
  EXPECT_NEAR(r.explanation.visual, 1.0, 1e-12);  // every environment has q > 0
  EXPECT_NEAR(r.explanation.visual * r.explanation.semantic, r.explanation.p, 1e-12);
  ASSERT_EQ(r.explanation.terms.size(), 3u);
  EXPECT_EQ(r.explanation.terms[0].environment, "forest");
  EXPECT_NEAR(r.explanation.terms[0].semantic, 0.723354, 1e-5);
  EXPECT_NEAR(r.explanation.terms[2].semantic, 0.023076, 1e-5);
  // Without membership (a method that does not fit it), the paper's max.
  ExpertResult max = model->Assess({0.1, 0.2, 0.7});
  EXPECT_EQ(max.explanation.rule, "max");
}

TEST(CaExpertSetsTest, TheCompilerTakesEachEnvironmentsBestPath) {
  auto vectors = wordvec::WordVectors::Load(KENNING_TEST_DATA "/vectors/small.glove.txt");
  ASSERT_TRUE(vectors.ok()) << vectors.status().ToString();
  SemanticSpace semantic(*vectors);
  auto concept_of = [](int64_t id, std::string name) {
    return ontology::Concept{id, name, name, {}, ontology::ConceptKind::kEnvironment, "t", ""};
  };
  using ontology::RelationType;
  // forest is_a nature with 0.3, stored first, and forest is_a woods is_a
  // nature with 0.9 × 0.9; park related_to nature (no weight: 0.5).
  auto graph = ontology::KnowledgeGraph::Build(
      {concept_of(1, "forest"), concept_of(2, "woods"), concept_of(3, "nature"),
       concept_of(4, "park"), concept_of(5, "room")},
      {{10, 1, 3, RelationType::kIsA, 0.3, "alice", ""},
       {11, 1, 2, RelationType::kIsA, 0.9, "bob", ""},
       {12, 2, 3, RelationType::kIsA, 0.9, "bob", ""},
       {13, 4, 3, RelationType::kRelatedTo, std::nullopt, "carol", ""}});
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  ontology::CompetenceStatement s;
  s.id = 7;
  s.polarity = ontology::Polarity::kNotCompetent;
  s.concept_text = "nature";
  auto st = CompileStatement(*graph, s, {"forest", "park", "room"}, semantic, DefaultMethod());
  ASSERT_TRUE(st.ok()) << st.status().ToString();
  EXPECT_EQ(st->text, "not competent in nature");
  EXPECT_DOUBLE_EQ(st->graph.at(0).first, 0.81);
  EXPECT_EQ(st->graph.at(0).second, "forest is_a woods (bob, 0.9) is_a nature (bob, 0.9)");
  EXPECT_DOUBLE_EQ(st->graph.at(1).first, 0.5);
  EXPECT_EQ(st->graph.at(1).second, "park related_to nature (carol, 0.5)");
  EXPECT_DOUBLE_EQ(st->graph.at(2).first, 0.0);  // room: the graph leaves it out
}

}  // namespace
}  // namespace kenning::reasoning
