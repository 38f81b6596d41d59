#include "search/half.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace kenning::search {
namespace {

uint16_t Bits(float x) { return ToHalf(x).bits; }

TEST(HalfTest, RoundsHandWorkedValuesToNearestEven) {
  EXPECT_EQ(Bits(1.0f), 0x3c00);
  EXPECT_EQ(Bits(-2.0f), 0xc000);
  EXPECT_EQ(Bits(0.0f), 0x0000);
  EXPECT_EQ(Bits(-0.0f), 0x8000);
  // 1/3 = 1.0101…₂ × 2⁻²: the ten kept bits 0101010101, the next 0 → 0x3555.
  EXPECT_EQ(Bits(1.0f / 3.0f), 0x3555);
  // Halfway cases: 1 + 2⁻¹¹ lies between 1 (even) and 1 + 2⁻¹⁰ (odd) → 1;
  // 1 + 3·2⁻¹¹ between 1 + 2⁻¹⁰ (odd) and 1 + 2·2⁻¹⁰ (even) → the latter.
  EXPECT_EQ(Bits(1.0f + 0x1p-11f), 0x3c00);
  EXPECT_EQ(Bits(1.0f + 3 * 0x1p-11f), 0x3c02);
  EXPECT_EQ(Bits(1.0f + 0x1p-11f + 0x1p-20f), 0x3c01);  // just past halfway
  // The largest half is 65504; 65520 is halfway to 65536 and ties to even,
  // which is the infinity.
  EXPECT_EQ(Bits(65504.0f), 0x7bff);
  EXPECT_EQ(Bits(65519.99f), 0x7bff);
  EXPECT_EQ(Bits(65520.0f), 0x7c00);
  EXPECT_EQ(Bits(1e6f), 0x7c00);
  EXPECT_EQ(Bits(-std::numeric_limits<float>::infinity()), 0xfc00);
  const uint16_t nan = Bits(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(nan & 0x7c00, 0x7c00);
  EXPECT_NE(nan & 0x03ff, 0);
  // Subnormals count units of 2⁻²⁴: 2⁻²⁵ is half a unit (ties to 0),
  // 1.5·2⁻²⁵ three quarters (→ 1), 3·2⁻²⁵ one and a half (ties to 2).
  EXPECT_EQ(Bits(0x1p-24f), 0x0001);
  EXPECT_EQ(Bits(0x1p-25f), 0x0000);
  EXPECT_EQ(Bits(1.5f * 0x1p-25f), 0x0001);
  EXPECT_EQ(Bits(3 * 0x1p-25f), 0x0002);
  EXPECT_EQ(Bits(-3 * 0x1p-25f), 0x8002);
  // 2⁻¹⁴ (1024 units) is the smallest normal; 1023.5 units tie up to it.
  EXPECT_EQ(Bits(0x1p-14f), 0x0400);
  EXPECT_EQ(Bits(0x1p-14f - 0x1p-25f), 0x0400);
  EXPECT_EQ(Bits(0x1p-14f - 3 * 0x1p-25f), 0x03fe);  // 1022.5 units tie to 1022
}

TEST(HalfTest, WidensHandWorkedValuesExactly) {
  EXPECT_EQ(ToFloat({0x3c00}), 1.0f);
  EXPECT_EQ(ToFloat({0x3555}), 0.333251953125f);
  EXPECT_EQ(ToFloat({0x7bff}), 65504.0f);
  EXPECT_EQ(ToFloat({0x0001}), 0x1p-24f);
  EXPECT_EQ(ToFloat({0x03ff}), 1023 * 0x1p-24f);
  EXPECT_EQ(ToFloat({0xc000}), -2.0f);
  EXPECT_TRUE(std::signbit(ToFloat({0x8000})));
  EXPECT_EQ(ToFloat({0x7c00}), std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(ToFloat({0x7e00})));
}

TEST(HalfTest, EveryHalfSurvivesTheRoundTrip) {
  for (uint32_t b = 0; b <= 0xffff; ++b) {
    const Half h{static_cast<uint16_t>(b)};
    const float x = ToFloat(h);
    if (std::isnan(x)) continue;
    ASSERT_EQ(ToHalf(x).bits, h.bits) << std::hex << b;
  }
}

// For floats in the half range: no half is nearer than the result, and a
// tie goes to the even significand. The neighbours are the halves one bit
// pattern up and down, so this does not depend on how ToHalf computes.
TEST(HalfTest, RandomFloatsRoundToTheNearestHalf) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> exponent(-26.0f, 16.0f);
  std::uniform_real_distribution<float> significand(1.0f, 2.0f);
  for (int i = 0; i < 200000; ++i) {
    const float x = std::ldexp(significand(rng), static_cast<int>(std::floor(exponent(rng))));
    if (x >= 65520.0f) continue;
    const Half h = ToHalf(x);
    const double err = std::abs(double(ToFloat(h)) - x);
    for (int step : {-1, 1}) {
      const int other = h.bits + step;
      if (other < 0 || other >= 0x7c00) continue;
      const double alt = std::abs(double(ToFloat({static_cast<uint16_t>(other)})) - x);
      ASSERT_LE(err, alt) << x;
      if (err == alt) {
        ASSERT_EQ(h.bits % 2, 0) << x;
      }
    }
  }
}

TEST(HalfTest, ArraysConvertElementByElement) {
  const float in[] = {1.0f, -0.5f, 3.0f, 65504.0f};
  Half half[4];
  float back[4];
  ToHalf(in, 4, half);
  ToFloat(half, 4, back);
  EXPECT_EQ(half[1].bits, 0xb800);  // −0.5 = −1 × 2⁻¹: exponent 14
  for (int i = 0; i < 4; ++i) EXPECT_EQ(back[i], in[i]);
}

}  // namespace
}  // namespace kenning::search
