#include "search/normalization.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "search/knn.h"

namespace kenning::search {
namespace {

constexpr Eigen::Index kBlock = 512;  // rows per distance block (512 × n floats)

double ExactMean(const Matrix& x) {
  const Eigen::Index n = x.rows();
  double sum = 0;
  for (Eigen::Index start = 0; start < n; start += kBlock) {
    const Eigen::Index rows = std::min(kBlock, n - start);
    Matrix d2 = PairwiseSquaredDistances(x.middleRows(start, rows), x);
    for (Eigen::Index r = 0; r < rows; ++r) {
      // Pairs (i, j) with j > i, each counted once.
      for (Eigen::Index j = start + r + 1; j < n; ++j) sum += std::sqrt(double{d2(r, j)});
    }
  }
  return sum / (static_cast<double>(n) * static_cast<double>(n - 1) / 2);
}

}  // namespace

StatusOr<MeanDistanceEstimate> MeanPairwiseDistance(const Matrix& x,
                                                    const MeanDistanceOptions& options) {
  const int64_t n = x.rows();
  if (n < 2) {
    return InvalidArgumentError("mean pairwise distance needs at least 2 vectors, got " +
                                std::to_string(n));
  }
  if (!x.allFinite()) return InvalidArgumentError("the space holds NaN or infinite values");
  MeanDistanceEstimate e;
  if (n <= options.exact_limit) {
    e.mean = ExactMean(x);
    e.pairs = n * (n - 1) / 2;
    e.exact = true;
    return e;
  }
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<int64_t> first(0, n - 1), second(0, n - 2);
  const int64_t m = std::max<int64_t>(options.sample_pairs, 2);
  double sum = 0, sum_sq = 0;
  for (int64_t p = 0; p < m; ++p) {
    int64_t i = first(rng), j = second(rng);
    if (j >= i) ++j;  // uniform over j != i
    double d = (x.row(i) - x.row(j)).cast<double>().norm();
    sum += d;
    sum_sq += d * d;
  }
  e.mean = sum / static_cast<double>(m);
  double variance = std::max(0.0, (sum_sq - m * e.mean * e.mean) / static_cast<double>(m - 1));
  e.standard_error = std::sqrt(variance / static_cast<double>(m));
  e.pairs = m;
  return e;
}

StatusOr<MeanDistanceEstimate> NormalizeToUnitMeanDistance(Matrix& x,
                                                           const MeanDistanceOptions& options) {
  KENNING_ASSIGN_OR_RETURN(MeanDistanceEstimate e, MeanPairwiseDistance(x, options));
  if (!(e.mean > 0)) {
    return FailedPreconditionError("every vector is identical (mean distance 0); cannot normalise");
  }
  x *= static_cast<float>(1.0 / e.mean);
  return e;
}

}  // namespace kenning::search
