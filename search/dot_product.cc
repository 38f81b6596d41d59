#include "search/dot_product.h"

#include <cpuid.h>
#include <immintrin.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace kenning::search {
namespace {

// Both paths sum lane j of eight partial sums over elements j, j+8, ...,
// reduce the lanes as ((0+1)+(2+3)) + ((4+5)+(6+7)), then add the remaining
// n mod 8 products in order: one row alone and a row of a 4-row block give
// the same bits.

// Stored rows are floats or halves; a half row's every function gives the
// bits its float function gives on the row widened to floats (the widening
// is exact).
float Widen(float x) { return x; }
float Widen(Half x) { return ToFloat(x); }

// Out of line, so that no caller's target can contract it into an FMA.
template <typename T>
__attribute__((noinline)) float Tail(const T* x, const float* y, int from, int n, float sum) {
  for (int j = from; j < n; ++j) sum += Widen(x[j]) * y[j];
  return sum;
}

float PortableDot(const float* x, const float* y, int n) {
  float lane[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  const int body = n - n % 8;
  for (int j = 0; j < body; j += 8) {
    for (int l = 0; l < 8; ++l) lane[l] += x[j + l] * y[j + l];
  }
  float sum =
      ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
  return Tail(x, y, body, n, sum);
}

#define KENNING_AVX2 __attribute__((target("avx2,fma,f16c")))

// The portable path widens a half row first.
float PortableDot(const Half* x, const float* y, int n) {
  thread_local std::vector<float> row;
  row.resize(static_cast<size_t>(n));
  ToFloat(x, n, row.data());
  return PortableDot(row.data(), y, n);
}

KENNING_AVX2 inline __m256 Load8(const float* p) { return _mm256_loadu_ps(p); }
KENNING_AVX2 inline __m256 Load8(const Half* p) {
  return _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}

KENNING_AVX2 float Reduce(__m256 s) {
  alignas(32) float lane[8];
  _mm256_store_ps(lane, s);
  return ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
}

template <typename T>
KENNING_AVX2 float AvxDot(const T* x, const float* y, int n) {
  __m256 s = _mm256_setzero_ps();
  const int body = n - n % 8;
  for (int j = 0; j < body; j += 8) s = _mm256_fmadd_ps(Load8(x + j), _mm256_loadu_ps(y + j), s);
  return Tail(x, y, body, n, Reduce(s));
}

template <typename T>
KENNING_AVX2 void AvxDotsOfRows(const T* const* rows, int64_t count, int cols, const float* x,
                                float* out) {
  const int body = cols - cols % 8;
  int64_t r = 0;
  for (; r + 4 <= count; r += 4) {
    const T* a0 = rows[r];
    const T* a1 = rows[r + 1];
    const T* a2 = rows[r + 2];
    const T* a3 = rows[r + 3];
    __m256 s0 = _mm256_setzero_ps(), s1 = s0, s2 = s0, s3 = s0;
    for (int j = 0; j < body; j += 8) {
      const __m256 xv = _mm256_loadu_ps(x + j);
      s0 = _mm256_fmadd_ps(Load8(a0 + j), xv, s0);
      s1 = _mm256_fmadd_ps(Load8(a1 + j), xv, s1);
      s2 = _mm256_fmadd_ps(Load8(a2 + j), xv, s2);
      s3 = _mm256_fmadd_ps(Load8(a3 + j), xv, s3);
    }
    out[r] = Tail(a0, x, body, cols, Reduce(s0));
    out[r + 1] = Tail(a1, x, body, cols, Reduce(s1));
    out[r + 2] = Tail(a2, x, body, cols, Reduce(s2));
    out[r + 3] = Tail(a3, x, body, cols, Reduce(s3));
  }
  for (; r < count; ++r) out[r] = AvxDot(rows[r], x, cols);
}

// Contiguous rows (row-major, `cols` apart) through a kernel over row
// pointers, 64 rows at a time.
template <typename T, void (*RowsKernel)(const T* const*, int64_t, int, const float*, float*)>
void ContiguousDots(const T* a, int64_t rows, int cols, const float* x, float* out) {
  constexpr int64_t kStep = 64;
  const T* pointers[kStep];
  for (int64_t start = 0; start < rows; start += kStep) {
    const int64_t count = std::min(kStep, rows - start);
    for (int64_t r = 0; r < count; ++r) pointers[r] = a + (start + r) * cols;
    RowsKernel(pointers, count, cols, x, out + start);
  }
}

// R rows × Q queries: R·Q accumulators, each summed exactly as AvxDot sums
// one row (the same FMA per 8 lanes in the same order, then Reduce and Tail).
template <int R, int Q, typename T>
KENNING_AVX2 void AvxTile(const T* a, int cols, const float* const* xs, float* const* outs,
                          int64_t row) {
  const int body = cols - cols % 8;
  const float* x[Q];
  const T* r[R];
  __m256 s[R][Q];
#pragma GCC unroll 4
  for (int q = 0; q < Q; ++q) x[q] = xs[q];
#pragma GCC unroll 2
  for (int i = 0; i < R; ++i) {
    r[i] = a + (row + i) * cols;
#pragma GCC unroll 4
    for (int q = 0; q < Q; ++q) s[i][q] = _mm256_setzero_ps();
  }
  for (int j = 0; j < body; j += 8) {
    __m256 rv[R];
#pragma GCC unroll 2
    for (int i = 0; i < R; ++i) rv[i] = Load8(r[i] + j);
#pragma GCC unroll 4
    for (int q = 0; q < Q; ++q) {
      const __m256 xv = _mm256_loadu_ps(x[q] + j);
#pragma GCC unroll 2
      for (int i = 0; i < R; ++i) s[i][q] = _mm256_fmadd_ps(rv[i], xv, s[i][q]);
    }
  }
  for (int i = 0; i < R; ++i) {
    for (int q = 0; q < Q; ++q) outs[q][row + i] = Tail(r[i], x[q], body, cols, Reduce(s[i][q]));
  }
}

template <int R, typename T>
KENNING_AVX2 void AvxTileRows(const T* a, int cols, const float* const* xs, int count,
                              float* const* outs, int64_t row) {
  int q = 0;
  for (; q + 4 <= count; q += 4) AvxTile<R, 4>(a, cols, xs + q, outs + q, row);
  switch (count - q) {
    case 3: AvxTile<R, 3>(a, cols, xs + q, outs + q, row); break;
    case 2: AvxTile<R, 2>(a, cols, xs + q, outs + q, row); break;
    case 1: AvxTile<R, 1>(a, cols, xs + q, outs + q, row); break;
    default: break;
  }
}

template <typename T>
KENNING_AVX2 void AvxDotsMany(const T* a, int64_t rows, int cols, const float* const* xs, int count,
                              float* const* outs) {
  // Two rows at a time stay in L1 while every query passes over them.
  int64_t r = 0;
  for (; r + 2 <= rows; r += 2) AvxTileRows<2>(a, cols, xs, count, outs, r);
  if (r < rows) AvxTileRows<1>(a, cols, xs, count, outs, r);
}

KENNING_AVX2 void AvxSquaredDistances(const float* a, int64_t rows, int cols, const float* x,
                                      float* out) {
  const int body = cols - cols % 8;
  for (int64_t r = 0; r < rows; ++r) {
    const float* row = a + r * cols;
    __m256 s = _mm256_setzero_ps();
    for (int j = 0; j < body; j += 8) {
      const __m256 diff = _mm256_sub_ps(_mm256_loadu_ps(row + j), _mm256_loadu_ps(x + j));
      s = _mm256_fmadd_ps(diff, diff, s);
    }
    float sum = Reduce(s);
    for (int j = body; j < cols; ++j) sum += (row[j] - x[j]) * (row[j] - x[j]);
    out[r] = sum;
  }
}

// AVX-512 paths: sixteen lanes, lane j summing elements j, j+16, ... with
// the last n mod 16 elements folded in by one masked step, then the lanes
// reduced as the upper eight added to the lower eight and those as Reduce
// does. Every AVX-512 function sums one row in that order, so again a row
// alone, in a block or in a tile gives the same bits.

#define KENNING_AVX512 __attribute__((target("avx512f,avx512vl,avx2,fma,f16c")))

KENNING_AVX512 inline __m512 Load16(const float* p) { return _mm512_loadu_ps(p); }
KENNING_AVX512 inline __m512 Load16(const Half* p) {
  return _mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
}
// The first cols % 16 elements at p, zeros after them.
KENNING_AVX512 inline __m512 LoadTail(const float* p, int cols) {
  return _mm512_maskz_loadu_ps(static_cast<__mmask16>((1u << (cols % 16)) - 1u), p);
}
KENNING_AVX512 inline __m512 LoadTail(const Half* p, int cols) {
  alignas(32) Half part[16] = {};  // 16-bit masked loads would need AVX512BW
  std::memcpy(part, p, sizeof(Half) * static_cast<size_t>(cols % 16));
  return _mm512_cvtph_ps(_mm256_load_si256(reinterpret_cast<const __m256i*>(part)));
}

KENNING_AVX512 float Reduce512(__m512 s) {
  alignas(64) float lane[16];
  _mm512_store_ps(lane, s);
  return Reduce(_mm256_add_ps(_mm256_load_ps(lane), _mm256_load_ps(lane + 8)));
}

template <typename T>
KENNING_AVX512 float Avx512Dot(const T* x, const float* y, int n) {
  __m512 s = _mm512_setzero_ps();
  const int body = n - n % 16;
  for (int j = 0; j < body; j += 16) s = _mm512_fmadd_ps(Load16(x + j), _mm512_loadu_ps(y + j), s);
  if (body < n) s = _mm512_fmadd_ps(LoadTail(x + body, n), LoadTail(y + body, n), s);
  return Reduce512(s);
}

// R rows (pointers) against one query: R independent accumulators.
template <int R, typename T>
KENNING_AVX512 void Avx512RowBlock(const T* const* a, int cols, const float* x, float* out) {
  const int body = cols - cols % 16;
  __m512 s[R];
#pragma GCC unroll 8
  for (int i = 0; i < R; ++i) s[i] = _mm512_setzero_ps();
  for (int j = 0; j < body; j += 16) {
    const __m512 xv = _mm512_loadu_ps(x + j);
#pragma GCC unroll 8
    for (int i = 0; i < R; ++i) s[i] = _mm512_fmadd_ps(Load16(a[i] + j), xv, s[i]);
  }
  if (body < cols) {
    const __m512 xv = LoadTail(x + body, cols);
#pragma GCC unroll 8
    for (int i = 0; i < R; ++i) s[i] = _mm512_fmadd_ps(LoadTail(a[i] + body, cols), xv, s[i]);
  }
#pragma GCC unroll 8
  for (int i = 0; i < R; ++i) out[i] = Reduce512(s[i]);
}

template <typename T>
KENNING_AVX512 void Avx512DotsOfRows(const T* const* rows, int64_t count, int cols, const float* x,
                                     float* out) {
  int64_t r = 0;
  for (; r + 8 <= count; r += 8) Avx512RowBlock<8>(rows + r, cols, x, out + r);
  for (; r + 4 <= count; r += 4) Avx512RowBlock<4>(rows + r, cols, x, out + r);
  for (; r < count; ++r) Avx512RowBlock<1>(rows + r, cols, x, out + r);
}

// R rows × Q queries, R·Q accumulators: each pair summed as Avx512Dot sums it.
template <int R, int Q, typename T>
KENNING_AVX512 void Avx512Tile(const T* a, int cols, const float* const* xs, float* const* outs,
                               int64_t row) {
  const int body = cols - cols % 16;
  const T* r[R];
  __m512 s[R][Q];
#pragma GCC unroll 4
  for (int i = 0; i < R; ++i) {
    r[i] = a + (row + i) * cols;
#pragma GCC unroll 4
    for (int q = 0; q < Q; ++q) s[i][q] = _mm512_setzero_ps();
  }
  for (int j = 0; j < body; j += 16) {
    __m512 rv[R];
#pragma GCC unroll 4
    for (int i = 0; i < R; ++i) rv[i] = Load16(r[i] + j);
#pragma GCC unroll 4
    for (int q = 0; q < Q; ++q) {
      const __m512 xv = _mm512_loadu_ps(xs[q] + j);
#pragma GCC unroll 4
      for (int i = 0; i < R; ++i) s[i][q] = _mm512_fmadd_ps(rv[i], xv, s[i][q]);
    }
  }
  if (body < cols) {
    __m512 rv[R];
#pragma GCC unroll 4
    for (int i = 0; i < R; ++i) rv[i] = LoadTail(r[i] + body, cols);
#pragma GCC unroll 4
    for (int q = 0; q < Q; ++q) {
      const __m512 xv = LoadTail(xs[q] + body, cols);
#pragma GCC unroll 4
      for (int i = 0; i < R; ++i) s[i][q] = _mm512_fmadd_ps(rv[i], xv, s[i][q]);
    }
  }
  for (int i = 0; i < R; ++i) {
    for (int q = 0; q < Q; ++q) outs[q][row + i] = Reduce512(s[i][q]);
  }
}

template <int R, typename T>
KENNING_AVX512 void Avx512TileRows(const T* a, int cols, const float* const* xs, int count,
                                   float* const* outs, int64_t row) {
  int q = 0;
  for (; q + 4 <= count; q += 4) Avx512Tile<R, 4>(a, cols, xs + q, outs + q, row);
  switch (count - q) {
    case 3: Avx512Tile<R, 3>(a, cols, xs + q, outs + q, row); break;
    case 2: Avx512Tile<R, 2>(a, cols, xs + q, outs + q, row); break;
    case 1: Avx512Tile<R, 1>(a, cols, xs + q, outs + q, row); break;
    default: break;
  }
}

template <typename T>
KENNING_AVX512 void Avx512DotsMany(const T* a, int64_t rows, int cols, const float* const* xs,
                                   int count, float* const* outs) {
  if (count == 1) {  // one query: the row blocks keep more sums in flight
    ContiguousDots<T, Avx512DotsOfRows<T>>(a, rows, cols, xs[0], outs[0]);
    return;
  }
  // Four rows at a time stay in L1 while every query passes over them.
  int64_t r = 0;
  for (; r + 4 <= rows; r += 4) Avx512TileRows<4>(a, cols, xs, count, outs, r);
  for (; r < rows; ++r) Avx512TileRows<1>(a, cols, xs, count, outs, r);
}

KENNING_AVX512 void Avx512SquaredDistances(const float* a, int64_t rows, int cols, const float* x,
                                           float* out) {
  // No bit-identity contract here: four accumulators keep the FMAs in flight.
  const int body = cols - cols % 64;
  const int body16 = cols - cols % 16;
  for (int64_t r = 0; r < rows; ++r) {
    const float* row = a + r * cols;
    __m512 s0 = _mm512_setzero_ps(), s1 = s0, s2 = s0, s3 = s0;
    int j = 0;
    for (; j < body; j += 64) {
      const __m512 d0 = _mm512_sub_ps(_mm512_loadu_ps(row + j), _mm512_loadu_ps(x + j));
      const __m512 d1 = _mm512_sub_ps(_mm512_loadu_ps(row + j + 16), _mm512_loadu_ps(x + j + 16));
      const __m512 d2 = _mm512_sub_ps(_mm512_loadu_ps(row + j + 32), _mm512_loadu_ps(x + j + 32));
      const __m512 d3 = _mm512_sub_ps(_mm512_loadu_ps(row + j + 48), _mm512_loadu_ps(x + j + 48));
      s0 = _mm512_fmadd_ps(d0, d0, s0);
      s1 = _mm512_fmadd_ps(d1, d1, s1);
      s2 = _mm512_fmadd_ps(d2, d2, s2);
      s3 = _mm512_fmadd_ps(d3, d3, s3);
    }
    for (; j < body16; j += 16) {
      const __m512 d = _mm512_sub_ps(_mm512_loadu_ps(row + j), _mm512_loadu_ps(x + j));
      s0 = _mm512_fmadd_ps(d, d, s0);
    }
    if (body16 < cols) {
      const __m512 d = _mm512_sub_ps(LoadTail(row + body16, cols), LoadTail(x + body16, cols));
      s0 = _mm512_fmadd_ps(d, d, s0);
    }
    out[r] = Reduce512(_mm512_add_ps(_mm512_add_ps(s0, s1), _mm512_add_ps(s2, s3)));
  }
}

#undef KENNING_AVX512

enum class Isa { kPortable, kAvx2, kAvx512 };

// F16C (half loads) came with every processor that has AVX2 and FMA. Not
// every compiler's __builtin_cpu_supports knows it: CPUID leaf 1, ECX bit 29.
bool HasF16c() {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  return __get_cpuid(1, &eax, &ebx, &ecx, &edx) && (ecx & (1u << 29)) != 0;
}

bool HasAvx2() {
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && HasF16c();
}

Isa Detect() {
  if (const char* forced = std::getenv("KENNING_ISA")) {  // for comparisons and tests
    const std::string name(forced);
    if (name == "portable") return Isa::kPortable;
    if (name == "avx2" && HasAvx2()) return Isa::kAvx2;
  }
  if (HasAvx2() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")) {
    return Isa::kAvx512;
  }
  if (HasAvx2()) return Isa::kAvx2;
  return Isa::kPortable;
}

Isa Kernels() {
  static const Isa isa = Detect();
  return isa;
}

template <typename T>
float Dot(const T* x, const float* y, int n) {
  switch (Kernels()) {
    case Isa::kAvx512: return Avx512Dot(x, y, n);
    case Isa::kAvx2: return AvxDot(x, y, n);
    case Isa::kPortable: break;
  }
  return PortableDot(x, y, n);
}

template <typename T>
void Dots(const T* a, int64_t rows, int cols, const float* x, float* out) {
  switch (Kernels()) {
    case Isa::kAvx512: return ContiguousDots<T, Avx512DotsOfRows<T>>(a, rows, cols, x, out);
    case Isa::kAvx2: return ContiguousDots<T, AvxDotsOfRows<T>>(a, rows, cols, x, out);
    case Isa::kPortable: break;
  }
  for (int64_t r = 0; r < rows; ++r) out[r] = PortableDot(a + r * cols, x, cols);
}

template <typename T>
void DotsOfRows(const T* const* rows, int64_t count, int cols, const float* x, float* out) {
  switch (Kernels()) {
    case Isa::kAvx512: return Avx512DotsOfRows(rows, count, cols, x, out);
    case Isa::kAvx2: return AvxDotsOfRows(rows, count, cols, x, out);
    case Isa::kPortable: break;
  }
  for (int64_t r = 0; r < count; ++r) out[r] = PortableDot(rows[r], x, cols);
}

template <typename T>
void DotsMany(const T* a, int64_t rows, int cols, const float* const* xs, int count,
              float* const* outs) {
  switch (Kernels()) {
    case Isa::kAvx512: return Avx512DotsMany(a, rows, cols, xs, count, outs);
    case Isa::kAvx2: return AvxDotsMany(a, rows, cols, xs, count, outs);
    case Isa::kPortable: break;
  }
  for (int q = 0; q < count; ++q) {
    for (int64_t r = 0; r < rows; ++r) outs[q][r] = PortableDot(a + r * cols, xs[q], cols);
  }
}

}  // namespace

const char* DotProductKernels() {
  switch (Kernels()) {
    case Isa::kAvx512: return "avx512";
    case Isa::kAvx2: return "avx2";
    case Isa::kPortable: break;
  }
  return "portable";
}

bool VectorKernels() { return Kernels() != Isa::kPortable; }

float DotProduct(const float* x, const float* y, int n) { return Dot(x, y, n); }
float DotProduct(const Half* x, const float* y, int n) { return Dot(x, y, n); }

void DotProducts(const float* a, int64_t rows, int cols, const float* x, float* out) {
  Dots(a, rows, cols, x, out);
}
void DotProducts(const Half* a, int64_t rows, int cols, const float* x, float* out) {
  Dots(a, rows, cols, x, out);
}

void DotProductsMany(const float* a, int64_t rows, int cols, const float* const* xs, int count,
                     float* const* outs) {
  DotsMany(a, rows, cols, xs, count, outs);
}
void DotProductsMany(const Half* a, int64_t rows, int cols, const float* const* xs, int count,
                     float* const* outs) {
  DotsMany(a, rows, cols, xs, count, outs);
}

void DotProductsOfRows(const float* const* rows, int64_t count, int cols, const float* x,
                       float* out) {
  DotsOfRows(rows, count, cols, x, out);
}
void DotProductsOfRows(const Half* const* rows, int64_t count, int cols, const float* x,
                       float* out) {
  DotsOfRows(rows, count, cols, x, out);
}

void SquaredDistances(const float* a, int64_t rows, int cols, const float* x, float* out) {
  switch (Kernels()) {
    case Isa::kAvx512: return Avx512SquaredDistances(a, rows, cols, x, out);
    case Isa::kAvx2: return AvxSquaredDistances(a, rows, cols, x, out);
    case Isa::kPortable: break;
  }
  for (int64_t r = 0; r < rows; ++r) {
    float sum = 0;
    for (int j = 0; j < cols; ++j) sum += (a[r * cols + j] - x[j]) * (a[r * cols + j] - x[j]);
    out[r] = sum;
  }
}

}  // namespace kenning::search
