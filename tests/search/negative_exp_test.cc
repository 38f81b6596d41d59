#include "search/negative_exp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace kenning::search {
namespace {

// Against the double-precision exp on a fine grid over the whole range, in
// lengths that leave every remainder of 8.
TEST(NegativeExpTest, MatchesExpWithinFourTenMillionths) {
  std::vector<float> t;
  for (int i = 0; i < 87000; ++i) t.push_back(static_cast<float>(i) * 0.001f);
  for (int64_t n : {static_cast<int64_t>(t.size()), int64_t{13}, int64_t{5}}) {
    std::vector<float> out(static_cast<size_t>(n), -1.0f);
    NegativeExp(t.data(), n, out.data());
    double worst = 0;
    for (int64_t i = 0; i < n; ++i) {
      const double want = std::exp(-static_cast<double>(t[static_cast<size_t>(i)]));
      worst = std::max(worst, std::abs(out[static_cast<size_t>(i)] - want) / want);
    }
    EXPECT_LT(worst, 4e-7) << n << " values";
  }
}

// e^0 = 1 exactly (the nearest image's kernel in every share); past 87 the
// kernel underflows to 0 instead of a denormal or garbage.
TEST(NegativeExpTest, IsOneAtZeroAndZeroPastTheRange) {
  const std::vector<float> t = {0.0f, 87.5f, 100.0f, 1e30f, INFINITY, 0.0f, 1.0f, 2.0f, 3.0f};
  std::vector<float> out(t.size(), -1.0f);
  NegativeExp(t.data(), static_cast<int64_t>(t.size()), out.data());
  EXPECT_EQ(out[0], 1.0f);
  EXPECT_EQ(out[1], 0.0f);
  EXPECT_EQ(out[2], 0.0f);
  EXPECT_EQ(out[3], 0.0f);
  EXPECT_EQ(out[4], 0.0f);
  EXPECT_EQ(out[5], 1.0f);
  EXPECT_NEAR(out[6], 0.36787944117, 1e-7);
  EXPECT_NEAR(out[8], 0.04978706837, 1e-8);
}

}  // namespace
}  // namespace kenning::search
