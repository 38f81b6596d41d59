#ifndef KENNING_SEARCH_NEGATIVE_EXP_H_
#define KENNING_SEARCH_NEGATIVE_EXP_H_

#include <cstdint>

namespace kenning::search {

//! out[i] = e^(−t[i]) for t[i] ≥ 0, in float: the Gaussian kernels of a
//! kernel-mass share, n at a time. Past t = 87 (below the smallest normal
//! float) the result is 0. On the AVX2 path (whenever VectorKernels(): DotProductKernels()
//! is not "portable") eight at a time, e^(−t) = 2^k · e^r with k the nearest
//! integer to −t·log₂e and |r| ≤ ln2/2, e^r from its degree-7 Taylor
//! polynomial: relative error below 4·10⁻⁷; the portable path calls std::exp.
void NegativeExp(const float* t, int64_t n, float* out);

}  // namespace kenning::search

#endif  // KENNING_SEARCH_NEGATIVE_EXP_H_
