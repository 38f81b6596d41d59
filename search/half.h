#ifndef KENNING_SEARCH_HALF_H_
#define KENNING_SEARCH_HALF_H_

#include <cstdint>

namespace kenning::search {

//! An IEEE 754 binary16 number, stored as its bits. The reference images
//! every frame is compared with are kept at this precision: a frame's scan
//! of them is bound by memory bandwidth, and half the bytes is half the
//! time. Features are L2-normalised or bounded, so 11 significant bits keep
//! a dot product of 1280 of them within about 1e-5 of its exact value.
struct Half {
  uint16_t bits = 0;
};
static_assert(sizeof(Half) == 2, "Half must be two bytes, packed in arrays");

//! The nearest binary16 number (ties to even); beyond ±65504 infinities,
//! NaN stays NaN. Below 2⁻¹⁴ in magnitude the result is subnormal.
Half ToHalf(float x);
//! The exact value of `h` as a float.
float ToFloat(Half h);

//! The same for `n` values (out may not alias in).
void ToHalf(const float* in, int64_t n, Half* out);
void ToFloat(const Half* in, int64_t n, float* out);

}  // namespace kenning::search

#endif  // KENNING_SEARCH_HALF_H_
