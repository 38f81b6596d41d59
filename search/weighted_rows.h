#ifndef KENNING_SEARCH_WEIGHTED_ROWS_H_
#define KENNING_SEARCH_WEIGHTED_ROWS_H_

#include <cstdint>

namespace kenning::search {

//! out[i] = Σ_j w[j] · a[j·cols + i] for i < cols: the rows of a row-major
//! `a` (rows × cols) summed with weights w (rows), i.e. aᵀw. For a matrix
//! stored column-major by the caller this is the product with every row at
//! once, without the horizontal sums a row-by-row dot product needs: the
//! reference sketch keeps its N × r projections as r rows of N. On the AVX2
//! path (whenever VectorKernels()) eight outputs at a
//! time, four rows per pass over a block of outputs. Both paths add the rows
//! in order j = 0, 1, ...; the AVX2 path fuses each multiply-add, so the two
//! may differ in the last bits.
void WeightedSumOfRows(const float* a, int64_t rows, int64_t cols, const float* w, float* out);
//! The same over the first `cols` columns of rows that lie `stride` floats
//! apart (row j at a + j·stride; stride ≥ cols): columns [c, c + cols) of a
//! wider matrix when `a` points at column c.
void WeightedSumOfRows(const float* a, int64_t rows, int64_t cols, int64_t stride, const float* w,
                       float* out);

}  // namespace kenning::search

#endif  // KENNING_SEARCH_WEIGHTED_ROWS_H_
