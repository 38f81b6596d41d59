#include "reasoning/known_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reasoning/ca_zero.h"
#include "tests/reasoning/plane_points.h"

namespace kenning::reasoning {
namespace {

using testing::Rows;
using testing::V2;

// Environment a at (0, 0) and (0, 1), b at (6, 0) and (6, 1); raw features,
// unit scale, S = 1. Memory: competent at (0, 0), not competent at (6, 0).
// Each memory's neighbourhood over {a, b} is (1, 0) or (0, 1) up to e⁻³⁶.
class KnownCalibrationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    method_ = PaperMethod();
    method_.visual = VisualRelatedness::kKernelMassShare;
    method_.known = KnownMeasure::kEnvironmentOverlap;
    auto space = VisualSpace::Build({{"a", Rows({{0, 0}, {0, 1}})}, {"b", Rows({{6, 0}, {6, 1}})}},
                                    method_, 1.0, 1.0);
    ASSERT_TRUE(space.ok()) << space.status().ToString();
    space_ = *space;
    auto memory = Memory::Build(space_, {{1, true, ExperienceSource::kHuman, V2(0, 0)},
                                         {2, false, ExperienceSource::kHuman, V2(6, 0)}});
    ASSERT_TRUE(memory.ok());
    memory_ = *memory;
  }
  // A frame's squared distances to the four reference images, ascending.
  static std::vector<float> ReferenceD2(float x, float y) {
    std::vector<float> d2 = {x * x + y * y, x * x + (y - 1) * (y - 1), (x - 6) * (x - 6) + y * y,
                             (x - 6) * (x - 6) + (y - 1) * (y - 1)};
    std::sort(d2.begin(), d2.end());
    return d2;
  }
  CaZeroResult At(float x, float y, const MethodConfig& m) {
    search::Vector g = space_.Features(V2(x, y));
    return AssessCaZero(memory_, g, space_.Neighbourhood(g), 1.0, m, ReferenceD2(x, y));
  }
  MethodConfig method_;
  VisualSpace space_;
  Memory memory_;
};

TEST_F(KnownCalibrationTest, TermsFollowTheirDefinitions) {
  // The frame (1, 0) with its distribution over {a, b} given as (0.8, 0.2).
  const std::array<KnownTerms, 2> t =
      KnownCalibrationTermsOf(memory_, V2(1, 0), {0.8, 0.2}, ReferenceD2(1, 0), 1.0, false);
  const KnownTerms& competent = t[0];
  const KnownTerms& incompetent = t[1];
  EXPECT_EQ(competent[0], 1.0);
  EXPECT_NEAR(competent[1], std::exp(-1.0), 1e-6);   // d² 1 to (0, 0)
  EXPECT_NEAR(competent[2], std::exp(-25.0), 1e-9);  // d² 25 to (6, 0)
  EXPECT_NEAR(incompetent[1], std::exp(-25.0), 1e-9);
  EXPECT_NEAR(incompetent[2], std::exp(-1.0), 1e-6);
  EXPECT_NEAR(competent[3], std::exp(-1.0), 1e-6);  // the nearest reference image
  EXPECT_NEAR(competent[4], std::exp(-4.0), 1e-6);  // the kernel at S*/2
  EXPECT_EQ(competent[5], 1.0);                     // a memory is not competent
  EXPECT_NEAR(competent[6], std::log(2.0), 1e-12);
  // Transfer for not competent: 0.2 · 1 / (0 + 1 + 1) + 0.8 · 0 = 0.1; the
  // competent side's environment terms are 0 (going on needs nearness).
  EXPECT_EQ(competent[7], 0.0);
  EXPECT_NEAR(incompetent[7], 0.1, 1e-6);
  // Overlaps: sqrt(0.2) with the not-competent memory, sqrt(0.8) with the
  // competent one, which only argues against a stop.
  EXPECT_EQ(competent[8], 0.0);
  EXPECT_NEAR(competent[9], std::sqrt(0.2), 1e-5);
  EXPECT_NEAR(incompetent[8], std::sqrt(0.2), 1e-5);
  EXPECT_NEAR(incompetent[9], std::sqrt(0.8), 1e-5);
  // Shares at width 0.6 over references {1, 2, 25, 26} and memories {1, 25}:
  // weights e^0, e^(−1/0.36), ≈0, ≈0 and e^0 (competent), ≈0; times the
  // nearest one's kernel, e^(−1).
  const double total = 2.0 + std::exp(-1.0 / 0.36);
  EXPECT_NEAR(competent[10], std::exp(-1.0) / total, 1e-6);
  EXPECT_NEAR(competent[11], 0.0, 1e-9);
  EXPECT_NEAR(incompetent[10], 0.0, 1e-9);
  EXPECT_NEAR(incompetent[11], std::exp(-1.0) / total, 1e-6);
}

// Far from everything the shares are 0 whichever neighbour is the nearest:
// the frame (0, −40) is at d² 1600 from the competent memory (0, 0) and the
// reference image there, the next ones 1681 and more away, so the competent
// share would be about 1/2 without the nearest kernel, e^(−1600) = 0 with it.
TEST_F(KnownCalibrationTest, SharesVanishFarFromEverything) {
  const std::array<KnownTerms, 2> t =
      KnownCalibrationTermsOf(memory_, V2(0, -40), {0.5, 0.5}, ReferenceD2(0, -40), 1.0, false);
  EXPECT_EQ(t[0][10], 0.0);
  EXPECT_EQ(t[1][11], 0.0);
}

// competent_environments: with both labels answered the competent side gets
// its transfer, 0.8 · 1 / (1 + 0 + 1) + 0.2 · 0 = 0.4, and its overlap
// sqrt(0.8); with competent memories only it still gets neither.
TEST_F(KnownCalibrationTest, CompetentEnvironmentsOnceBothLabelsAreAnswered) {
  const std::array<KnownTerms, 2> both =
      KnownCalibrationTermsOf(memory_, V2(1, 0), {0.8, 0.2}, ReferenceD2(1, 0), 1.0, true);
  EXPECT_NEAR(both[0][7], 0.4, 1e-6);
  EXPECT_NEAR(both[0][8], std::sqrt(0.8), 1e-5);
  EXPECT_NEAR(both[1][7], 0.1, 1e-6);  // the not-competent side as without
  EXPECT_NEAR(both[1][8], std::sqrt(0.2), 1e-5);
  auto one_label = Memory::Build(space_, {{1, true, ExperienceSource::kHuman, V2(0, 0)}});
  ASSERT_TRUE(one_label.ok());
  const std::array<KnownTerms, 2> competent_only =
      KnownCalibrationTermsOf(*one_label, V2(1, 0), {0.8, 0.2}, ReferenceD2(1, 0), 1.0, true);
  EXPECT_EQ(competent_only[0][7], 0.0);
  EXPECT_EQ(competent_only[0][8], 0.0);
}

TEST(KnownCalibrationFit, RecoversTheWeightsThatMadeTheData) {
  const std::vector<double> truth = {-1.0, 2.0, -1.5, 0.5, 0.0, 1.0,
                                     -0.5, 3.0, -2.0, 0.0, 1.5, -1.0};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<KnownExample> examples;
  for (int i = 0; i < 60000; ++i) {
    KnownExample e;
    e.terms[0] = 1;
    for (size_t k = 1; k < e.terms.size(); ++k) e.terms[k] = unit(rng);
    e.truth = unit(rng) < KnownProbability(truth, e.terms);
    examples.push_back(e);
  }
  auto fitted = FitKnownCalibration(examples);
  ASSERT_TRUE(fitted.ok()) << fitted.status().ToString();
  ASSERT_EQ(fitted->size(), truth.size());
  for (size_t k = 0; k < truth.size(); ++k) EXPECT_NEAR((*fitted)[k], truth[k], 0.25) << k;
}

// Only the intercept varies: the fit is the log-odds of the weighted share
// of true examples, 3 : 1 here, so w0 = ln 3 (the ridge λ = 1e-3 moves it by
// λ ln 3 / (4 · 3/4 · 1/4) ≈ 1.5e-3); an example of weight 3 counts as three
// copies of it.
TEST(KnownCalibrationFit, WeightsCountAsCopies) {
  KnownExample yes, no;
  yes.terms[0] = no.terms[0] = 1;
  yes.truth = true;
  yes.weight = 3;
  auto fitted = FitKnownCalibration({yes, no});
  ASSERT_TRUE(fitted.ok()) << fitted.status().ToString();
  EXPECT_NEAR((*fitted)[0], std::log(3.0) - 1e-3 * std::log(3.0) / 0.75, 1e-4);
  for (size_t k = 1; k < fitted->size(); ++k) EXPECT_EQ((*fitted)[k], 0.0) << k;
  yes.weight = 1;
  auto copies = FitKnownCalibration({yes, yes, yes, no});
  ASSERT_TRUE(copies.ok());
  EXPECT_NEAR((*copies)[0], (*fitted)[0], 1e-9);
}

TEST(KnownCalibrationFit, NeedsBothOutcomes) {
  std::vector<KnownExample> examples(10);
  for (KnownExample& e : examples) e.truth = true;
  EXPECT_EQ(FitKnownCalibration(examples).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FitKnownCalibration({}).status().code(), StatusCode::kInvalidArgument);
}

// P(L) = σ(−6 + 10 exp(−d²)), d the distance to the nearest memory of label
// L. Stop at 0.9; weight 5 puts the continue threshold at 1 − 0.1 / 5 = 0.98.
TEST_F(KnownCalibrationTest, ContinueNeedsTheWeightedProbability) {
  MethodConfig m = method_;
  m.known_calibration.enabled = true;
  m.known_calibration.weights.assign(kKnownCalibrationTerms, 0.0);
  m.known_calibration.weights[0] = -6;
  m.known_calibration.weights[1] = 10;
  m.known_calibration.stop_probability = 0.9;
  m.continue_weight = 5;
  // (0.1, 0): σ(−6 + 10 e^−0.01) = σ(3.9005) = 0.9802 ≥ 0.98.
  CaZeroResult near = At(0.1f, 0, m);
  EXPECT_EQ(near.source, "calibrated");
  EXPECT_NEAR(near.p_known, 1 / (1 + std::exp(-3.9005)), 1e-4);
  EXPECT_EQ(near.verdict, Verdict::kCompetent);
  EXPECT_EQ(near.nearest_id, 1);
  // (0.2, 0): σ(−6 + 10 e^−0.04) = σ(3.6079) = 0.9736: not enough to go on,
  // though it would stop.
  CaZeroResult farther = At(0.2f, 0, m);
  EXPECT_NEAR(farther.p_known, 1 / (1 + std::exp(-3.6079)), 1e-4);
  EXPECT_EQ(farther.verdict, Verdict::kUnknown);
  // (5.8, 0) on the other side: 0.9736 ≥ 0.9 stops.
  CaZeroResult stop = At(5.8f, 0, m);
  EXPECT_EQ(stop.verdict, Verdict::kIncompetent);
  EXPECT_EQ(stop.nearest_id, 2);
  EXPECT_LT(stop.competence, 0);
  // Weight 1: the continue threshold is the stop's 0.9.
  m.continue_weight = 1;
  EXPECT_EQ(At(0.2f, 0, m).verdict, Verdict::kCompetent);
}

TEST_F(KnownCalibrationTest, ALabelNoAnswerGaveIsNotKnown) {
  MethodConfig m = method_;
  m.known_calibration.enabled = true;
  m.known_calibration.weights.assign(kKnownCalibrationTerms, 0.0);
  // Term 5 (the memory holds the other label) is 1 for "not competent" only:
  // its model would say σ(10), the competent one σ(0) = 0.5.
  m.known_calibration.weights[5] = 10;
  auto only_competent = Memory::Build(space_, {{1, true, ExperienceSource::kHuman, V2(0, 0)}});
  ASSERT_TRUE(only_competent.ok());
  search::Vector g = space_.Features(V2(6, 0));
  CaZeroResult r =
      AssessCaZero(*only_competent, g, space_.Neighbourhood(g), 1.0, m, ReferenceD2(6, 0));
  // No answer said "not competent": that side is 0, not σ(10), and a frame
  // unlike the competent memory is unknown, not stopped by elimination.
  EXPECT_NEAR(r.p_known, 0.5, 1e-9);
  EXPECT_GT(r.label, 0);
  EXPECT_EQ(r.verdict, Verdict::kUnknown);
}

}  // namespace
}  // namespace kenning::reasoning
