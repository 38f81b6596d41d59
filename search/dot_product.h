#ifndef KENNING_SEARCH_DOT_PRODUCT_H_
#define KENNING_SEARCH_DOT_PRODUCT_H_

#include <cstdint>

#include "search/half.h"

namespace kenning::search {

//! x · y over `n` floats. Single-threaded; AVX-512 when the processor has
//! it, else AVX2+FMA, else portable code (checked once at run time;
//! KENNING_ISA=avx2 or =portable in the environment picks a lesser path, for
//! comparisons). Each path has its own summation order, the same in every
//! function below, so the bit-identity promises hold within one process.
float DotProduct(const float* x, const float* y, int n);
//! The same for a stored half row: bit-identical to DotProduct on the row
//! widened to floats (so are the Half overloads below).
float DotProduct(const Half* x, const float* y, int n);

//! The path the functions here run: "avx512", "avx2" or "portable".
const char* DotProductKernels();
//! True unless that path is "portable": the other vectorised kernels
//! (NegativeExp, WeightedSumOfRows) then take their AVX2 path.
bool VectorKernels();

//! out[i] = row i of `a` · x, for a row-major, contiguous `a` (rows × cols):
//! one query against stored embeddings, on the calling thread. Every out[i]
//! is bit-identical to DotProduct(a + i·cols, x, cols), so a caller may
//! compute a few rows alone and get the values a full scan would.
//!
//! Why not OpenBLAS sgemv: it wakes its thread pool for every call of this
//! size (the service runs one assessment per request thread) and its results
//! depend on the row blocking; blocks of 8 rows (AVX-512) or 4 (AVX2) keep
//! as many sums in flight (bench/scan_bench).
void DotProducts(const float* a, int64_t rows, int cols, const float* x, float* out);
void DotProducts(const Half* a, int64_t rows, int cols, const float* x, float* out);

//! The same for `count` rows anywhere (rows[i] points to `cols` floats):
//! out[i] = rows[i] · x, bit-identical to DotProduct(rows[i], x, cols).
void DotProductsOfRows(const float* const* rows, int64_t count, int cols, const float* x,
                       float* out);
void DotProductsOfRows(const Half* const* rows, int64_t count, int cols, const float* x,
                       float* out);

//! Several queries against the same rows in one pass: outs[q][i] = row i of
//! `a` · xs[q] for q < count, each bit-identical to DotProducts(a, rows, cols,
//! xs[q], outs[q]). A scan of a few thousand 1280-d rows alone is bound by
//! memory bandwidth; here each row is read from memory once for all queries,
//! so a batch costs little more than its first query (bench/knn_bench).
void DotProductsMany(const float* a, int64_t rows, int cols, const float* const* xs, int count,
                     float* const* outs);
void DotProductsMany(const Half* a, int64_t rows, int cols, const float* const* xs, int count,
                     float* const* outs);

//! out[i] = Σ_j (a[i·cols + j] − x[j])² for a row-major, contiguous `a`,
//! computed from the differences (no cancellation).
void SquaredDistances(const float* a, int64_t rows, int cols, const float* x, float* out);

}  // namespace kenning::search

#endif  // KENNING_SEARCH_DOT_PRODUCT_H_
