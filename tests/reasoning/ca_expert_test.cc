#include "reasoning/ca_expert.h"

#include <gtest/gtest.h>

#include <cmath>

#include "reasoning/visual_space.h"

namespace kenning::reasoning {
namespace {

search::Matrix Row2(float x, float y) { return (search::Matrix(1, 2) << x, y).finished(); }
search::Vector V2(float x, float y) { return (search::Vector(2) << x, y).finished(); }

MethodConfig Default() {
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;  // toy points, read off the plane
  m.fit_share_width = false;          // the shares below use the given S
  return m;
}

// The paper's example: office (computer desk), park, forest. A park-like view
// is as close to park as to forest; forest relates to "nature", park's word
// vector (by construction here) does not.
class CaExpertTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto space =
        VisualSpace::Build({{"office", Row2(0, 0)}, {"park", Row2(2, 0)}, {"forest", Row2(2, 1)}},
                           Default(), 1.0, 1.0);
    ASSERT_TRUE(space.ok());
    space_ = *space;
    env_words_ = (search::Matrix(3, 2) << 0, 1,  // office: orthogonal to nature
                  0, 1,                          // park: word vector gets it wrong
                  1, 0)                          // forest: nature
                     .finished();
    ExpertStatement nature;
    nature.id = 1;
    nature.text = "not competent in nature";
    nature.concept_name = "nature";
    nature.concept_vector = V2(1, 0);
    auto model = ExpertModel::Build(env_words_, space_.names(), {nature}, Default());
    ASSERT_TRUE(model.ok());
    model_ = *model;
  }
  ExpertResult At(float x, float y) {
    return model_.Assess(space_.Relatedness(space_.Features(V2(x, y))));
  }
  VisualSpace space_;
  search::Matrix env_words_;
  ExpertModel model_;
};

TEST_F(CaExpertTest, OfficeViewHasLowProbabilityOfIncompetence) {
  // d² = 0, 4, 5: v_forest = e⁻⁵ / (1 + e⁻⁴ + e⁻⁵); s_forest = 1, others 0.
  double v_forest = std::exp(-5.0) / (1 + std::exp(-4.0) + std::exp(-5.0));
  ExpertResult r = At(0, 0);
  EXPECT_NEAR(r.p_incompetent, v_forest, 1e-6);
  EXPECT_FALSE(r.applies);
}

TEST_F(CaExpertTest, ParkViewIsAboutOneHalfExplainedByForest) {
  // (2, 0.5): d² = 4.25, 0.25, 0.25 → v_forest = 1 / (2 + e⁻⁴) ≈ 0.4955.
  double v_forest = 1.0 / (2 + std::exp(-4.0));
  ExpertResult r = At(2, 0.5);
  EXPECT_NEAR(r.p_incompetent, v_forest, 1e-6);
  EXPECT_EQ(r.explanation.environment, "forest");
  EXPECT_NEAR(r.explanation.visual, v_forest, 1e-6);
  EXPECT_NEAR(r.explanation.semantic, 1.0, 1e-6);
  EXPECT_EQ(r.explanation.statement, "not competent in nature");
  EXPECT_FALSE(r.competent);
  EXPECT_TRUE(r.applies);  // default threshold 0.3
}

TEST_F(CaExpertTest, KnowledgeGraphSuppliesRelationAndPath) {
  ExpertStatement nature;
  nature.id = 1;
  nature.text = "not competent in nature";
  nature.concept_vector = V2(1, 0);
  nature.graph[1] = {1.0, "park is_a nature (alice)"};
  auto model = ExpertModel::Build(env_words_, space_.names(), {nature}, Default());
  ASSERT_TRUE(model.ok());
  // At (2, 0) v_park = 1 / (1 + e⁻¹ + e⁻⁴) and now s_park = 1 by the graph.
  double v_park = 1.0 / (1 + std::exp(-1.0) + std::exp(-4.0));
  ExpertResult r = model->Assess(space_.Relatedness(space_.Features(V2(2, 0))));
  EXPECT_EQ(r.explanation.environment, "park");
  EXPECT_NEAR(r.p_incompetent, v_park, 1e-6);
  EXPECT_EQ(r.explanation.path, "park is_a nature (alice)");
}

TEST_F(CaExpertTest, ConflictGoesToTheLargerProbabilityAndShowsBoth) {
  ExpertStatement indoor{2, true, "competent in offices", "office", V2(0, 1), {}};
  ExpertStatement nature{1, false, "not competent in nature", "nature", V2(1, 0), {}};
  auto model = ExpertModel::Build(env_words_, space_.names(), {nature, indoor}, Default());
  ASSERT_TRUE(model.ok());
  // At the office: p_competent = v_office·1 is large, p_incompetent = v_forest tiny.
  ExpertResult office = model->Assess(space_.Relatedness(space_.Features(V2(0, 0))));
  EXPECT_TRUE(office.competent);
  ASSERT_FALSE(office.alternatives.empty());
  EXPECT_FALSE(office.alternatives.front().competent);
  // Exactly between park (s=1 for "offices" here) and forest (s=1 for nature):
  // equal probabilities, the tie goes to "not competent".
  ExpertResult tie = model->Assess({0.0, 0.5, 0.5});
  EXPECT_DOUBLE_EQ(tie.p_competent, tie.p_incompetent);
  EXPECT_FALSE(tie.competent);
}

// Only "competent" statements, none related to any environment (cosine
// clipped at 0): both maxima are 0, and the explanation is still a
// competent statement (with p = 0, so it does not apply), not the winner of
// a tie with "not competent" statements that do not exist.
TEST_F(CaExpertTest, UnrelatedStatementsOfOnePolarityExplainWithProbabilityZero) {
  ExpertStatement a{3, true, "competent in deserts", "desert", V2(-1, 0), {}};
  ExpertStatement b{4, true, "competent in caves", "cave", V2(0, -1), {}};
  auto model = ExpertModel::Build(env_words_, space_.names(), {a, b}, Default());
  ASSERT_TRUE(model.ok());
  for (const auto& v : {std::vector<double>{0.2, 0.3, 0.5}, std::vector<double>{0, 0, 0}}) {
    ExpertResult r = model->Assess(v);
    EXPECT_EQ(r.p_competent, 0.0);
    EXPECT_EQ(r.p_incompetent, 0.0);
    EXPECT_TRUE(r.competent);
    EXPECT_FALSE(r.applies);
    EXPECT_EQ(r.explanation.statement, "competent in deserts");
    EXPECT_EQ(r.explanation.p, 0.0);
    ASSERT_EQ(r.alternatives.size(), 1u);
    EXPECT_EQ(r.alternatives[0].statement, "competent in caves");
  }
}

TEST_F(CaExpertTest, PaperSemanticKernelUsesNormalisedEuclideanDistance) {
  MethodConfig paper = PaperMethod();
  search::Matrix words =
      (search::Matrix(2, 2) << 0, 0, 2, 0).finished();  // mean pairwise distance 2
  auto model = ExpertModel::Build(words, {"x", "y"}, {}, paper);
  ASSERT_TRUE(model.ok());
  EXPECT_DOUBLE_EQ(model->semantic_scale(), 2.0);
  // Concept (1, 0) is 1 from both: normalised distance 0.5 → exp(−0.25).
  std::vector<double> s = model->SemanticRelatedness(V2(1, 0));
  EXPECT_NEAR(s[0], std::exp(-0.25), 1e-6);
  EXPECT_NEAR(s[1], std::exp(-0.25), 1e-6);
}

TEST_F(CaExpertTest, PaperVisualKernelUsesTheClassMeanPrototype) {
  auto space = VisualSpace::Build({{"e", (search::Matrix(2, 2) << 0, 0, 2, 0).finished()}},
                                  PaperMethod(), 1.0, 1.0);
  ASSERT_TRUE(space.ok());
  // Prototype (1, 0); the frame (1, 1) is 1 away → exp(−1).
  std::vector<double> v = space->Relatedness(space->Features(V2(1, 1)));
  EXPECT_NEAR(v[0], std::exp(-1.0), 1e-6);
}

TEST_F(CaExpertTest, PreviewRanksEnvironmentsBySemanticRelatedness) {
  ExpertStatement nature{1, false, "not competent in nature", "nature", V2(1, 0), {}};
  std::vector<ExpertEvidence> ranked = model_.Preview(nature);
  ASSERT_EQ(ranked.size(), 3u);
  EXPECT_EQ(ranked[0].environment, "forest");
  EXPECT_DOUBLE_EQ(ranked[0].p, 1.0);
}

TEST_F(CaExpertTest, RejectsMismatchedDimensions) {
  ExpertStatement bad{1, false, "not competent in nature", "nature", search::Vector::Zero(3), {}};
  EXPECT_EQ(ExpertModel::Build(env_words_, space_.names(), {bad}, Default()).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(ExpertModel::Build(env_words_, {"a"}, {}, Default()).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace kenning::reasoning
