#include "search/half.h"

#include <cstring>

namespace kenning::search {
namespace {

uint32_t BitsOf(float x) {
  uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

float FloatOf(uint32_t b) {
  float x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

}  // namespace

Half ToHalf(float x) {
  uint32_t b = BitsOf(x);
  const auto sign = static_cast<uint16_t>((b >> 16) & 0x8000u);
  b &= 0x7fffffffu;
  if (b >= 0x7f800000u) {  // infinity, or NaN (kept quiet)
    return {static_cast<uint16_t>(sign | 0x7c00u | (b > 0x7f800000u ? 0x0200u : 0u))};
  }
  // 65520 lies halfway between the largest half, 65504 (odd significand),
  // and 65536: ties to even round it, and all beyond, to infinity.
  if (b >= 0x477ff000u) return {static_cast<uint16_t>(sign | 0x7c00u)};
  if (b < 0x38800000u) {
    // Below 2⁻¹⁴ the result counts units of 2⁻²⁴. Adding 0.5, whose ulp is
    // 2⁻²⁴, lets the float addition round (to nearest even) into the low
    // bits; a carry to 2¹⁰ units is the smallest normal half, as it should.
    const uint32_t units = BitsOf(FloatOf(b) + 0.5f) - 0x3f000000u;
    return {static_cast<uint16_t>(sign | units)};
  }
  // Rebias the exponent (127 → 15) and round the 13 dropped bits to nearest
  // even; a carry out of the significand moves the exponent up, as it should.
  const uint32_t odd = (b >> 13) & 1u;
  b += 0xc8000000u + 0x0fffu + odd;
  return {static_cast<uint16_t>(sign | (b >> 13))};
}

float ToFloat(Half h) {
  const uint32_t sign = static_cast<uint32_t>(h.bits & 0x8000u) << 16;
  const uint32_t exponent = (h.bits >> 10) & 0x1fu, significand = h.bits & 0x03ffu;
  if (exponent == 0x1f) return FloatOf(sign | 0x7f800000u | (significand << 13));
  if (exponent == 0) {  // zero or subnormal: significand × 2⁻²⁴, exact in float
    const float magnitude = static_cast<float>(significand) * 0x1p-24f;
    return sign ? -magnitude : magnitude;
  }
  return FloatOf(sign | ((exponent + 112) << 23) | (significand << 13));
}

void ToHalf(const float* in, int64_t n, Half* out) {
  for (int64_t i = 0; i < n; ++i) out[i] = ToHalf(in[i]);
}

void ToFloat(const Half* in, int64_t n, float* out) {
  for (int64_t i = 0; i < n; ++i) out[i] = ToFloat(in[i]);
}

}  // namespace kenning::search
