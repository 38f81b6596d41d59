#include "search/weighted_rows.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

#include "search/dot_product.h"

namespace kenning::search {
namespace {

// Outputs per block: 4 KB of sums stay in L1 while every row passes over them.
constexpr int64_t kBlock = 1024;

#define KENNING_AVX2 __attribute__((target("avx2,fma")))

KENNING_AVX2 void AvxBlock(const float* a, int64_t rows, int64_t stride, const float* w,
                           int64_t from, int64_t to, float* out) {
  const int64_t body = from + (to - from) / 8 * 8;
  for (int64_t i = from; i < to; ++i) out[i] = 0;
  int64_t j = 0;
  for (; j + 4 <= rows; j += 4) {
    const float* r0 = a + j * stride;
    const float* r1 = r0 + stride;
    const float* r2 = r1 + stride;
    const float* r3 = r2 + stride;
    const __m256 w0 = _mm256_set1_ps(w[j]), w1 = _mm256_set1_ps(w[j + 1]);
    const __m256 w2 = _mm256_set1_ps(w[j + 2]), w3 = _mm256_set1_ps(w[j + 3]);
    for (int64_t i = from; i < body; i += 8) {
      __m256 s = _mm256_loadu_ps(out + i);
      s = _mm256_fmadd_ps(w0, _mm256_loadu_ps(r0 + i), s);
      s = _mm256_fmadd_ps(w1, _mm256_loadu_ps(r1 + i), s);
      s = _mm256_fmadd_ps(w2, _mm256_loadu_ps(r2 + i), s);
      s = _mm256_fmadd_ps(w3, _mm256_loadu_ps(r3 + i), s);
      _mm256_storeu_ps(out + i, s);
    }
    for (int64_t i = body; i < to; ++i) {
      out[i] = std::fma(
          w[j + 3], r3[i],
          std::fma(w[j + 2], r2[i], std::fma(w[j + 1], r1[i], std::fma(w[j], r0[i], out[i]))));
    }
  }
  for (; j < rows; ++j) {
    const float* r = a + j * stride;
    const __m256 wj = _mm256_set1_ps(w[j]);
    for (int64_t i = from; i < body; i += 8) {
      _mm256_storeu_ps(out + i,
                       _mm256_fmadd_ps(wj, _mm256_loadu_ps(r + i), _mm256_loadu_ps(out + i)));
    }
    for (int64_t i = body; i < to; ++i) out[i] = std::fma(w[j], r[i], out[i]);
  }
}

void PortableBlock(const float* a, int64_t rows, int64_t stride, const float* w, int64_t from,
                   int64_t to, float* out) {
  for (int64_t i = from; i < to; ++i) out[i] = 0;
  for (int64_t j = 0; j < rows; ++j) {
    const float* r = a + j * stride;
    for (int64_t i = from; i < to; ++i) out[i] += w[j] * r[i];
  }
}

}  // namespace

void WeightedSumOfRows(const float* a, int64_t rows, int64_t cols, const float* w, float* out) {
  WeightedSumOfRows(a, rows, cols, cols, w, out);
}

void WeightedSumOfRows(const float* a, int64_t rows, int64_t cols, int64_t stride, const float* w,
                       float* out) {
  static const bool avx2 = VectorKernels();
  for (int64_t from = 0; from < cols; from += kBlock) {
    const int64_t to = std::min(cols, from + kBlock);
    if (avx2) {
      AvxBlock(a, rows, stride, w, from, to, out);
    } else {
      PortableBlock(a, rows, stride, w, from, to, out);
    }
  }
}

}  // namespace kenning::search
