#include "search/weighted_rows.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <random>
#include <vector>

#include "search/dot_product.h"

namespace kenning::search {
namespace {

// A 3 × 2 case worked out by hand: out = 2·(1, 2) − 1·(3, 4) + 0.5·(6, 8)
// = (2 − 3 + 3, 4 − 4 + 4) = (2, 4).
TEST(WeightedSumOfRowsTest, SumsTheRowsWithTheirWeights) {
  const float a[] = {1, 2, 3, 4, 6, 8};
  const float w[] = {2, -1, 0.5f};
  float out[2] = {-7, -7};  // overwritten, not added to
  WeightedSumOfRows(a, 3, 2, w, out);
  EXPECT_EQ(out[0], 2.0f);
  EXPECT_EQ(out[1], 4.0f);
}

// Columns 1 and 2 of a 3 × 4 matrix: rows 4 floats apart, 2 outputs; the
// columns outside the range never enter a sum.
TEST(WeightedSumOfRowsTest, SumsAColumnRangeOfAWiderMatrix) {
  const float a[] = {100, 1, 2, 100, 100, 3, 4, 100, 100, 6, 8, 100};
  const float w[] = {2, -1, 0.5f};
  float out[3] = {-7, -7, -7};
  WeightedSumOfRows(a + 1, 3, 2, 4, w, out);
  EXPECT_EQ(out[0], 2.0f);   // 2·1 − 3 + 0.5·6
  EXPECT_EQ(out[1], 4.0f);   // 2·2 − 4 + 0.5·8
  EXPECT_EQ(out[2], -7.0f);  // past the outputs asked for
}

// Random rows and weights of every shape asked for, summed, each case handed
// to `check(rows, cols, a, w, out)`.
template <typename Check>
void ForEachShape(unsigned seed, std::initializer_list<int> row_counts,
                  std::initializer_list<int> col_counts, const Check& check) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  for (int rows : row_counts) {
    for (int cols : col_counts) {
      std::vector<float> a(static_cast<size_t>(rows) * cols), w(static_cast<size_t>(rows));
      for (auto& x : a) x = normal(rng);
      for (auto& x : w) x = normal(rng);
      std::vector<float> out(static_cast<size_t>(cols));
      WeightedSumOfRows(a.data(), rows, cols, w.data(), out.data());
      check(rows, cols, a, w, out);
    }
  }
}

// Every shape the blocks and tails meet (rows not a multiple of 4, outputs
// not a multiple of 8, more outputs than one block of 1024; 143 rows: a
// memory bound's residual), against the sum in double: within float
// rounding of Σ|w_j a_ji|.
TEST(WeightedSumOfRowsTest, MatchesTheSumInDoubleForEveryShape) {
  ForEachShape(13, {1, 3, 4, 7, 64, 143}, {1, 7, 8, 13, 1024, 2987},
               [](int rows, int cols, const auto& a, const auto& w, const auto& out) {
                 for (int i = 0; i < cols; ++i) {
                   double sum = 0, magnitude = 0;
                   for (int j = 0; j < rows; ++j) {
                     const double term =
                         static_cast<double>(w[j]) * a[static_cast<size_t>(j) * cols + i];
                     sum += term;
                     magnitude += std::abs(term);
                   }
                   ASSERT_NEAR(out[i], sum, 1e-6 * rows * magnitude + 1e-30)
                       << rows << " × " << cols << ", output " << i;
                 }
               });
}

// The vector path adds each output's rows in order j = 0, 1, ..., one fused
// multiply-add each, whatever its blocking: exactly the scalar chain
// fma(w_j, a_ji, ·) from 0.
TEST(WeightedSumOfRowsTest, VectorPathFusesEachRowInOrder) {
  if (!VectorKernels()) GTEST_SKIP() << "the portable path neither fuses nor promises bits";
  ForEachShape(17, {5, 8, 12, 143}, {9, 16, 31, 1280},
               [](int rows, int cols, const auto& a, const auto& w, const auto& out) {
                 for (int i = 0; i < cols; ++i) {
                   float chain = 0;
                   for (int j = 0; j < rows; ++j)
                     chain = std::fma(w[j], a[static_cast<size_t>(j) * cols + i], chain);
                   ASSERT_EQ(out[i], chain) << rows << " × " << cols << ", output " << i;
                 }
               });
}

}  // namespace
}  // namespace kenning::search
