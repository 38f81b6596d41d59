#include "reasoning/metrics.h"

#include <gtest/gtest.h>

namespace kenning::reasoning {
namespace {

TEST(MetricsTest, AurocPerfectReversedAndTies) {
  EXPECT_DOUBLE_EQ(*Auroc({0.9, 0.8, 0.1, 0.2}, {true, true, false, false}), 1.0);
  EXPECT_DOUBLE_EQ(*Auroc({0.1, 0.2, 0.9, 0.8}, {true, true, false, false}), 0.0);
  // All scores equal: every pair is a tie, AUROC 0.5.
  EXPECT_DOUBLE_EQ(*Auroc({0.5, 0.5, 0.5}, {true, false, false}), 0.5);
}

TEST(MetricsTest, AurocCountsPairsByHand) {
  // Positives 0.8, 0.4; negatives 0.6, 0.2. Pairs (pos > neg): (0.8,0.6) (0.8,0.2) (0.4,0.2)
  // = 3 of 4, and (0.4,0.6) lost.
  EXPECT_DOUBLE_EQ(*Auroc({0.8, 0.4, 0.6, 0.2}, {true, true, false, false}), 0.75);
  // One tie (0.4 vs 0.4) counts half: wins (0.8,0.4) (0.8,0.2) (0.4,0.2) + 0.5 = 3.5 of 4.
  EXPECT_DOUBLE_EQ(*Auroc({0.8, 0.4, 0.4, 0.2}, {true, true, false, false}), 0.875);
}

TEST(MetricsTest, AurocRejectsOneClassAndSizeMismatch) {
  EXPECT_EQ(Auroc({0.1, 0.2}, {true, true}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Auroc({0.1}, {true, false}).status().code(), StatusCode::kInvalidArgument);
}

TEST(MetricsTest, FprAtTpr) {
  // 20 positives scored 1..20, negatives at 0.5, 1.5 and 19.5. Accepting 95% of
  // positives (19 of 20) needs threshold 2: negatives 19.5 passes → FPR 1/3.
  std::vector<double> s;
  std::vector<bool> y;
  for (int i = 1; i <= 20; ++i) {
    s.push_back(i);
    y.push_back(true);
  }
  for (double v : {0.5, 1.5, 19.5}) {
    s.push_back(v);
    y.push_back(false);
  }
  EXPECT_DOUBLE_EQ(*FprAtTpr(s, y), 1.0 / 3.0);
}

TEST(MetricsTest, ExpectedCalibrationErrorByHand) {
  // Bin [0.9,1.0): p 0.95, 0.95 with outcomes 1, 0 → |0.95 − 0.5| = 0.45, weight 2/4.
  // Bin [0.1,0.2): p 0.15, 0.15 with outcomes 0, 0 → |0.15 − 0| = 0.15, weight 2/4.
  double ece = *ExpectedCalibrationError({0.95, 0.95, 0.15, 0.15}, {true, false, false, false});
  EXPECT_NEAR(ece, 0.5 * 0.45 + 0.5 * 0.15, 1e-12);
  EXPECT_EQ(ExpectedCalibrationError({1.5}, {true}).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace kenning::reasoning
