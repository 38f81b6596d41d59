#include "search/normalization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace kenning::search {
namespace {

// The three vertices of an equilateral triangle with side 3: every pair is at
// distance 3, so the mean is 3 and after normalisation every side is 1.
Matrix Triangle() {
  Matrix t(3, 2);
  t << 0, 0, 3, 0, 1.5f, static_cast<float>(1.5 * std::sqrt(3.0));
  return t;
}

TEST(NormalizationTest, EquilateralTriangleExact) {
  Matrix t = Triangle();
  StatusOr<MeanDistanceEstimate> e = NormalizeToUnitMeanDistance(t);
  ASSERT_TRUE(e.ok());
  EXPECT_TRUE(e->exact);
  EXPECT_EQ(e->pairs, 3);
  EXPECT_NEAR(e->mean, 3.0, 1e-6);
  EXPECT_NEAR((t.row(0) - t.row(1)).norm(), 1.0f, 1e-6f);
  EXPECT_NEAR((t.row(1) - t.row(2)).norm(), 1.0f, 1e-6f);
  EXPECT_NEAR((t.row(0) - t.row(2)).norm(), 1.0f, 1e-6f);
}

// Points 0, 1, 3 on a line: distances 1, 3, 2, mean 2.
TEST(NormalizationTest, LineMeanByHand) {
  Matrix x(3, 1);
  x << 0, 1, 3;
  EXPECT_NEAR(MeanPairwiseDistance(x)->mean, 2.0, 1e-6);
}

// Sampled pairs of the triangle all have distance 3: mean 3, standard error 0.
TEST(NormalizationTest, SampledTriangleHasZeroError) {
  MeanDistanceOptions options;
  options.exact_limit = 0;
  options.sample_pairs = 1000;
  MeanDistanceEstimate e = *MeanPairwiseDistance(Triangle(), options);
  EXPECT_FALSE(e.exact);
  EXPECT_NEAR(e.mean, 3.0, 1e-6);
  EXPECT_NEAR(e.standard_error, 0.0, 1e-6);
}

TEST(NormalizationTest, SampledEstimateAgreesWithExactWithinItsError) {
  std::mt19937 rng(11);
  std::normal_distribution<float> normal;
  Matrix x(1500, 16);
  for (int r = 0; r < x.rows(); ++r) {
    for (int c = 0; c < x.cols(); ++c) x(r, c) = normal(rng) * (c < 4 ? 3.0f : 1.0f);
  }
  MeanDistanceEstimate exact = *MeanPairwiseDistance(x);
  MeanDistanceOptions options;
  options.exact_limit = 100;
  options.sample_pairs = 50'000;
  MeanDistanceEstimate sampled = *MeanPairwiseDistance(x, options);
  EXPECT_TRUE(exact.exact);
  EXPECT_GT(sampled.standard_error, 0);
  EXPECT_LT(std::abs(sampled.mean - exact.mean), 4 * sampled.standard_error);
}

TEST(NormalizationTest, Errors) {
  Matrix one(1, 3);
  one.setZero();
  EXPECT_EQ(MeanPairwiseDistance(one).status().code(), StatusCode::kInvalidArgument);
  Matrix same = Matrix::Ones(4, 3);
  EXPECT_EQ(NormalizeToUnitMeanDistance(same).status().code(), StatusCode::kFailedPrecondition);
  Matrix inf = Matrix::Zero(2, 2);
  inf(1, 0) = std::numeric_limits<float>::infinity();
  EXPECT_EQ(MeanPairwiseDistance(inf).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace kenning::search
