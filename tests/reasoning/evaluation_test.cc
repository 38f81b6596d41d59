#include "reasoning/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reasoning/space_calibration.h"

namespace kenning {
namespace {

TEST(SpaceCalibrationTest, GridHasKnownKernelWidth) {
  // A 5 × 5 grid with spacing h: every nearest other point is h away, so
  // exp(−h²/S²) = 0.5 gives S* = h / sqrt(ln 2).
  const float h = 0.3f;
  Matrix grid(25, 2);
  for (int i = 0; i < 25; ++i) {
    grid(i, 0) = h * static_cast<float>(i % 5);
    grid(i, 1) = h * static_cast<float>(i / 5);
  }
  auto s = CalibratedKernelWidth(grid);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(*s, h / std::sqrt(std::log(2.0)), 1e-5);
}

TEST(SpaceCalibrationTest, TwoDistancesSolvedByHand) {
  // Points 0, 1, 3 on a line: nearest distances 1, 1, 2. Solve
  // (2 e^(−1/S²) + e^(−4/S²)) / 3 = 0.5 with u = e^(−1/S²): u⁴ + 2u − 1.5 = 0,
  // u ≈ 0.68889 (Newton by hand), S² = −1 / ln u.
  Matrix x = (Matrix(3, 1) << 0, 1, 3).finished();
  double u = 0.7;
  for (int i = 0; i < 30; ++i) u -= (std::pow(u, 4) + 2 * u - 1.5) / (4 * std::pow(u, 3) + 2);
  auto s = CalibratedKernelWidth(x);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(*s, std::sqrt(-1.0 / std::log(u)), 1e-6);
}

TEST(SpaceCalibrationTest, EquilateralTriangleMeanDistance) {
  Matrix tri = (Matrix(3, 2) << 0, 0, 2, 0, 1, std::sqrt(3.0f)).finished();
  EXPECT_NEAR(*MeanPairwiseDistance(tri), 2.0, 1e-5);
}

TEST(SpaceCalibrationTest, RejectsTooFewOrDuplicatePoints) {
  EXPECT_EQ(CalibratedKernelWidth(Matrix::Zero(1, 2)).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(CalibratedKernelWidth(Matrix::Zero(4, 2)).status().code(),
            StatusCode::kInvalidArgument);
  Matrix nan = Matrix::Zero(2, 2);
  nan(0, 0) = std::nanf("");
  EXPECT_EQ(MeanPairwiseDistance(nan).status().code(), StatusCode::kInvalidArgument);
}

// Six tight clusters, each on its own axis of 6-D (apart before and after L2
// normalisation): every evaluation has a clear answer.
LabelledSet Clusters(int per_class, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0, 0.05f);
  LabelledSet s;
  s.classes = {"forest", "coast", "kitchen", "office", "street", "bedroom"};
  s.x.resize(6 * per_class, 6);
  for (int c = 0; c < 6; ++c) {
    for (int k = 0; k < per_class; ++k) {
      int row = c * per_class + k;
      for (int j = 0; j < 6; ++j) s.x(row, j) = noise(rng);
      s.x(row, c) += 10.0f;
      s.label.push_back(c);
    }
  }
  return s;
}

TEST(EvaluationTest, SeparableClustersAreSolvedByTheDefaultMethod) {
  EvalData data;
  data.references = Clusters(20, 1);
  data.memory = Clusters(20, 2);
  data.queries = Clusters(40, 3);
  // Word space: "nature" is the first axis; forest and coast lie on it.
  data.env_words_unit = Matrix::Zero(6, 3);
  for (int c = 0; c < 6; ++c) data.env_words_unit(c, c < 2 ? 0 : 1 + c % 2) = 1;
  data.env_words_raw = data.env_words_unit;
  data.concept_unit = data.concept_raw = (Vector(3) << 1, 0, 0).finished();
  data.statement_classes = {"forest", "coast"};
  EvalOptions options;
  options.splits = 3;
  options.known_classes = 3;
  options.routes = 5;
  options.frames_per_leg = 15;
  auto r = Evaluate(data, DefaultMethod(), options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->zero_auroc, 1.0);
  EXPECT_DOUBLE_EQ(r->expert_auroc, 1.0);
  EXPECT_DOUBLE_EQ(r->expert_explained_in_class, 1.0);
  // One ask per environment on the first pass, none on the second, no mistakes.
  EXPECT_DOUBLE_EQ(r->asks_pass1, 2.0);
  EXPECT_DOUBLE_EQ(r->asks_pass2, 0.0);
  EXPECT_DOUBLE_EQ(r->wrong_unasked, 0.0);
  EXPECT_EQ(r->tradeoff.size(), options.thresholds.size());
}

}  // namespace
}  // namespace kenning
