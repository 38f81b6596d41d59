#include "reasoning/ca_zero.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/reasoning/plane_points.h"

namespace kenning::reasoning {
namespace {

using testing::Rows;
using testing::V2;

MethodConfig RawNearest() {
  MethodConfig m = PaperMethod();
  m.known_threshold = 0.5;
  return m;
}

// Two environments on a line; raw features, unit scale, S = 1, so every value
// below is exp(−d²) of a distance read off the picture.
class CaZeroTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto space = VisualSpace::Build({{"a", Rows({{0, 0}})}, {"b", Rows({{3, 0}})}}, RawNearest(),
                                    /*mean_pairwise_distance=*/1.0, /*kernel_width=*/1.0);
    ASSERT_TRUE(space.ok()) << space.status().ToString();
    space_ = *space;
    auto memory = Memory::Build(space_, {{1, true, ExperienceSource::kHuman, V2(0, 0)},
                                         {2, false, ExperienceSource::kHuman, V2(3, 0)}});
    ASSERT_TRUE(memory.ok());
    memory_ = *memory;
  }
  CaZeroResult At(float x, float y, const MethodConfig& m) {
    search::Vector g = space_.Features(V2(x, y));
    return AssessCaZero(memory_, g, space_.Neighbourhood(g), 1.0, m, {});
  }
  VisualSpace space_;
  Memory memory_;
};

TEST_F(CaZeroTest, EmptyMemoryIsUnknownWithZeroProbability) {
  CaZeroResult r = AssessCaZero(Memory(), V2(0, 0), {}, 1.0, RawNearest(), {});
  EXPECT_EQ(r.p_known, 0.0);
  EXPECT_FALSE(r.has_nearest);
  EXPECT_EQ(r.verdict, Verdict::kUnknown);
}

TEST_F(CaZeroTest, NearestLabelSignsTheKernel) {
  CaZeroResult near_a = At(0.5, 0, RawNearest());
  EXPECT_NEAR(near_a.p_known, std::exp(-0.25), 1e-6);
  EXPECT_EQ(near_a.nearest_id, 1);
  EXPECT_NEAR(near_a.distance, 0.5, 1e-6);
  EXPECT_NEAR(near_a.competence, std::exp(-0.25), 1e-6);
  EXPECT_EQ(near_a.verdict, Verdict::kCompetent);

  CaZeroResult near_b = At(2.5, 0, RawNearest());
  EXPECT_EQ(near_b.nearest_id, 2);
  EXPECT_NEAR(near_b.competence, -std::exp(-0.25), 1e-6);
  EXPECT_EQ(near_b.verdict, Verdict::kIncompetent);
}

TEST_F(CaZeroTest, FarFrameIsUnknown) {
  // (1.5, 2) is sqrt(6.25) from both memories: P = exp(−6.25) ≈ 0.0019.
  CaZeroResult r = At(1.5, 2, RawNearest());
  EXPECT_NEAR(r.p_known, std::exp(-6.25), 1e-6);
  EXPECT_EQ(r.verdict, Verdict::kUnknown);
}

TEST_F(CaZeroTest, KernelWeightedVoteOfKNearest) {
  MethodConfig m = RawNearest();
  m.competence_k = 2;
  // At (1, 0): d² = 1 to a (competent), 4 to b. Relative weights 1 and exp(−3);
  // label = (1 − e⁻³)/(1 + e⁻³); P(known) = e⁻¹.
  CaZeroResult r = At(1, 0, m);
  double label = (1 - std::exp(-3.0)) / (1 + std::exp(-3.0));
  EXPECT_NEAR(r.competence, std::exp(-1.0) * label, 1e-6);
}

TEST_F(CaZeroTest, EnvironmentOverlapGeneralisesAnAnswerToItsEnvironment) {
  MethodConfig m = RawNearest();
  m.features = VisualFeatures::kRaw;
  m.visual = VisualRelatedness::kKernelMassShare;
  m.known = KnownMeasure::kEnvironmentOverlap;
  auto space = VisualSpace::Build({{"a", Rows({{0, 0}, {0, 1}})}, {"b", Rows({{6, 0}, {6, 1}})}}, m,
                                  1.0, 1.0);
  ASSERT_TRUE(space.ok());
  auto memory = Memory::Build(*space, {{7, true, ExperienceSource::kHuman, V2(0, 0)}});
  ASSERT_TRUE(memory.ok());
  // (0, 2.5) is 2.5 from the memory: the nearest kernel says exp(−6.25), but the
  // frame and the memory both sit in environment a. Their distributions over
  // {a, b}: memory weights 1+e⁻¹ vs e⁻³⁶+e⁻³⁷ (≈ 1, 0); the frame weights
  // e⁻⁶·²⁵+e⁻²·²⁵ vs ≈ e⁻⁴² (≈ 1, 0), so the overlap is ≈ 1.
  search::Vector g = space->Features(V2(0, 2.5));
  CaZeroResult r = AssessCaZero(*memory, g, space->Neighbourhood(g), 1.0, m, {});
  EXPECT_GT(r.p_known, 0.999);
  EXPECT_EQ(r.source, "environment");
  EXPECT_EQ(r.verdict, Verdict::kCompetent);
  // Halfway between a and b the distributions are (0.5, 0.5) and (1, 0):
  // overlap sqrt(0.5) ≈ 0.707, still above the 0.5 threshold.
  search::Vector mid = space->Features(V2(3, 0.5));
  CaZeroResult half = AssessCaZero(*memory, mid, space->Neighbourhood(mid), 1.0, m, {});
  EXPECT_NEAR(half.p_known, std::sqrt(0.5), 1e-4);
}

TEST_F(CaZeroTest, MemoryRejectsWrongDimension) {
  search::Vector three = search::Vector::Zero(3);
  auto bad = Memory::Build(space_, {{9, true, ExperienceSource::kHuman, three}});
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace kenning::reasoning

namespace kenning::reasoning {
namespace {

// The frames of CaZeroTest's picture at P(known) = exp(−0.25) ≈ 0.779 and
// exp(−0.09) ≈ 0.914; weight 4 puts the continue threshold at
// 1 − (1 − 0.5) / 4 = 0.875.
TEST_F(CaZeroTest, ContinueNeedsStrongerEvidenceThanAStop) {
  MethodConfig weighted = RawNearest();
  weighted.continue_weight = 4;
  EXPECT_DOUBLE_EQ(ContinueThreshold(weighted), 0.875);
  EXPECT_DOUBLE_EQ(ContinueThreshold(RawNearest()), 0.5);
  EXPECT_EQ(At(0.5, 0, RawNearest()).verdict, Verdict::kCompetent);
  EXPECT_EQ(At(0.5, 0, weighted).verdict, Verdict::kUnknown);
  EXPECT_EQ(At(0.3, 0, weighted).verdict, Verdict::kCompetent);
  // Near b (not competent): request_assistance keeps the plain threshold.
  EXPECT_EQ(At(3.5, 0, weighted).verdict, Verdict::kIncompetent);
}

TEST(MethodFromSpecTest, ChangesTheNamedSettings) {
  auto m = MethodFromSpec("default/weight=4/coverage=0.3/peak=0.6/threshold=0.4/k=10");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->name, "default/weight=4/coverage=0.3/peak=0.6/threshold=0.4/k=10");
  EXPECT_EQ(m->continue_weight, 4);
  EXPECT_EQ(m->overlap_min_coverage, 0.3);
  EXPECT_EQ(m->overlap_min_peak, 0.6);
  EXPECT_EQ(m->known_threshold, 0.4);
  EXPECT_EQ(m->overlap_k, 10);
  EXPECT_EQ(m->known, KnownMeasure::kEnvironmentOverlap);
  auto envs = MethodFromSpec("default/envs=1/calibrated=1");
  ASSERT_TRUE(envs.ok()) << envs.status().ToString();
  EXPECT_TRUE(envs->known_calibration.competent_environments);
  EXPECT_FALSE(MethodFromSpec("default")->known_calibration.competent_environments);
  EXPECT_EQ(MethodFromSpec("paper/speed=3").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(MethodFromSpec("paper/weight=x").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(MethodFromSpec("best").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace kenning::reasoning
