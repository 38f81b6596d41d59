#include "reasoning/space_calibration.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace kenning {
namespace {

// Squared distances between all rows (n × n), clamped at 0.
Matrix SquaredDistances(const Matrix& x) {
  Vector norms = x.rowwise().squaredNorm();
  Matrix d2 = -2.0f * (x * x.transpose());
  d2.colwise() += norms;
  d2.rowwise() += norms.transpose();
  return d2.cwiseMax(0.0f);
}

Status CheckRows(const Matrix& x) {
  if (x.rows() < 2)
    return InvalidArgumentError("need at least two embeddings, got " + std::to_string(x.rows()));
  if (!x.allFinite()) return InvalidArgumentError("embeddings contain NaN or infinite values");
  return Status::Ok();
}

}  // namespace

StatusOr<double> MeanPairwiseDistance(const Matrix& x) {
  KENNING_RETURN_IF_ERROR(CheckRows(x));
  Matrix d2 = SquaredDistances(x);
  double sum = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < x.rows(); ++j) sum += std::sqrt(static_cast<double>(d2(i, j)));
  }
  double pairs = static_cast<double>(x.rows()) * static_cast<double>(x.rows() - 1) / 2.0;
  if (!(sum > 0))
    return InvalidArgumentError("all embeddings are identical; the space has no scale");
  return sum / pairs;
}

StatusOr<double> CalibratedKernelWidth(const Matrix& x) {
  KENNING_RETURN_IF_ERROR(CheckRows(x));
  Matrix d2 = SquaredDistances(x);
  std::vector<double> nn(static_cast<size_t>(x.rows()));
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    d2(i, i) = std::numeric_limits<float>::infinity();
    nn[static_cast<size_t>(i)] = d2.row(i).minCoeff();
  }
  auto mean_kernel = [&](double s) {
    double m = 0;
    for (double v : nn) m += std::exp(-v / (s * s));
    return m / static_cast<double>(nn.size());
  };
  double hi = 1;
  while (mean_kernel(hi) < 0.5) {
    hi *= 2;
    if (hi > 1e30) return InvalidArgumentError("nearest-neighbour distances are not finite");
  }
  double lo = hi;
  while (mean_kernel(lo) > 0.5) {
    lo /= 2;
    if (lo < 1e-30)
      return InvalidArgumentError("more than half of the embeddings are duplicates; S* is 0");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    double mid = 0.5 * (lo + hi);
    (mean_kernel(mid) < 0.5 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace kenning
