#include "search/negative_exp.h"

#include <immintrin.h>

#include <cmath>
#include <cstring>

#include "search/dot_product.h"

namespace kenning::search {
namespace {

constexpr float kLimit = 87.0f;
constexpr float kLog2e = 1.44269504088896341f;
// ln 2 in two parts: the first has few enough bits that k·kLn2High is exact
// for every |k| ≤ 126.
constexpr float kLn2High = 0.693359375f;
constexpr float kLn2Low = -2.12194440e-4f;

#define KENNING_AVX2 __attribute__((target("avx2,fma")))

KENNING_AVX2 __m256 Exp8(__m256 t) {
  const __m256 x = _mm256_sub_ps(_mm256_setzero_ps(), _mm256_min_ps(t, _mm256_set1_ps(kLimit)));
  const __m256 k = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(kLog2e)),
                                   _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256 r = _mm256_fnmadd_ps(k, _mm256_set1_ps(kLn2High), x);
  r = _mm256_fnmadd_ps(k, _mm256_set1_ps(kLn2Low), r);
  // Horner from 1/7! down to 1/0!.
  __m256 p = _mm256_set1_ps(1.0f / 5040);
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 720));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 120));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 24));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 6));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(0.5f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f));
  // 2^k from its exponent bits (k ≥ −126 since t ≤ 87).
  const __m256i bits =
      _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(k), _mm256_set1_epi32(127)), 23);
  const __m256 e = _mm256_mul_ps(p, _mm256_castsi256_ps(bits));
  return _mm256_and_ps(e, _mm256_cmp_ps(t, _mm256_set1_ps(kLimit), _CMP_LE_OQ));
}

KENNING_AVX2 void AvxNegativeExp(const float* t, int64_t n, float* out) {
  int64_t i = 0;
  for (; i + 8 <= n; i += 8) _mm256_storeu_ps(out + i, Exp8(_mm256_loadu_ps(t + i)));
  if (i == n) return;
  float in[8] = {0, 0, 0, 0, 0, 0, 0, 0}, result[8];
  std::memcpy(in, t + i, static_cast<size_t>(n - i) * sizeof(float));
  _mm256_storeu_ps(result, Exp8(_mm256_loadu_ps(in)));
  std::memcpy(out + i, result, static_cast<size_t>(n - i) * sizeof(float));
}

#undef KENNING_AVX2

bool Avx2() {
  static const bool avx2 = VectorKernels();
  return avx2;
}

}  // namespace

void NegativeExp(const float* t, int64_t n, float* out) {
  if (Avx2()) return AvxNegativeExp(t, n, out);
  for (int64_t i = 0; i < n; ++i) out[i] = t[i] > kLimit ? 0.0f : std::exp(-t[i]);
}

}  // namespace kenning::search
