#include "search/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace kenning::search {
namespace {

// Points on a 5 × 5 grid with spacing h: every point's nearest other point is
// at distance h, so mean exp(−h²/S²) = exp(−h²/S²) = 0.5 ⇒ S* = h / √ln 2.
TEST(CalibrationTest, GridHasKnownKernelWidth) {
  const double h = 2.0;
  Matrix grid(25, 2);
  for (int i = 0; i < 25; ++i)
    grid.row(i) << static_cast<float>(h * (i % 5)), static_cast<float>(h * (i / 5));
  CalibrationOptions options;
  options.dataset = "grid";
  options.date_utc = "2024-01-01T00:00:00Z";
  StatusOr<CalibrationReport> r = Calibrate(grid, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->n, 25);
  EXPECT_NEAR(r->s_star, 2.0 / std::sqrt(std::log(2.0)), 1e-8);  // 2.4022448
  EXPECT_DOUBLE_EQ(r->distances.min, h);
  EXPECT_DOUBLE_EQ(r->distances.max, h);
  EXPECT_DOUBLE_EQ(r->distances.mean, h);
  EXPECT_EQ(r->date_utc, "2024-01-01T00:00:00Z");
}

// Half the images at d = 1, half at d = 3: exp(−1/S²) + exp(−9/S²) = 1.
// With u = exp(−1/S²), u + u⁹ = 1 gives u ≈ 0.824308 (by hand, bisection on u),
// S = 1/√(−ln u) ≈ 2.27496.
TEST(CalibrationTest, TwoDistanceSetSolvedIndependently) {
  std::vector<double> d = {1, 1, 1, 1, 3, 3, 3, 3};
  StatusOr<KernelWidthSolution> s = SolveKernelWidth(d);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->s, 2.27496, 2e-5);
  EXPECT_LT(s->tolerance, 1e-9);
  // The same through point pairs: (0,1) and (100,101) at 1, (200,203), (300,303) at 3.
  Matrix points(8, 1);
  points << 0, 1, 100, 101, 200, 203, 300, 303;
  StatusOr<CalibrationReport> r = Calibrate(points, {});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->s_star, s->s, 1e-8);
  EXPECT_DOUBLE_EQ(r->distances.median, 2.0);  // between the 4th (1) and 5th (3) values
}

// 1..5: h = 4p; p10 = 1.4, p25 = 2, median 3, p75 4, p90 4.6.
TEST(CalibrationTest, QuantilesInterpolateLinearly) {
  std::vector<double> v = {5, 3, 1, 4, 2};
  DistanceSummary s = *Summarize(v);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_NEAR(s.p10, 1.4, 1e-12);
  EXPECT_DOUBLE_EQ(s.p25, 2);
  EXPECT_DOUBLE_EQ(s.median, 3);
  EXPECT_DOUBLE_EQ(s.p75, 4);
  EXPECT_NEAR(s.p90, 4.6, 1e-12);
  EXPECT_DOUBLE_EQ(s.max, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3);
}

TEST(CalibrationTest, HistogramCountsEveryValue) {
  std::vector<double> v = {0, 0.5, 1, 1, 2};
  Histogram h = MakeHistogram(v, 2);  // bins [0,1), [1,2]
  ASSERT_EQ(h.counts.size(), 2u);
  EXPECT_EQ(h.counts[0], 2);
  EXPECT_EQ(h.counts[1], 3);
}

TEST(CalibrationTest, Errors) {
  EXPECT_EQ(Calibrate(Matrix(0, 3), {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Calibrate(Matrix::Ones(1, 3), {}).status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(Calibrate(Matrix::Ones(4, 3), {}).status().code(), StatusCode::kFailedPrecondition);
  Matrix nan = Matrix::Zero(3, 2);
  nan(0, 0) = 1;
  nan(1, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(Calibrate(nan, {}).status().code(), StatusCode::kInvalidArgument);
  std::vector<double> none;
  EXPECT_EQ(SolveKernelWidth(none).status().code(), StatusCode::kInvalidArgument);
  std::vector<double> negative = {1, -1};
  EXPECT_EQ(SolveKernelWidth(negative).status().code(), StatusCode::kInvalidArgument);
  // Two of three distances zero: the mean kernel is >= 2/3 for every S.
  std::vector<double> duplicates = {0, 0, 1};
  EXPECT_EQ(SolveKernelWidth(duplicates).status().code(), StatusCode::kFailedPrecondition);
}

TEST(CalibrationTest, ReportRendersTextAndJson) {
  Matrix points(4, 1);
  points << 0, 1, 10, 12;
  CalibrationOptions options;
  options.dataset = "line";
  options.embedder_name = "test";
  CalibrationReport r = *Calibrate(points, options);
  std::string text = CalibrationReportText(r);
  EXPECT_NE(text.find("S*"), std::string::npos);
  EXPECT_NE(text.find("line"), std::string::npos);
  std::string json = CalibrationReportJson(r);
  EXPECT_NE(json.find("\"s_star\""), std::string::npos);
}

}  // namespace
}  // namespace kenning::search
