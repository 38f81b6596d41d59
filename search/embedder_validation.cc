#include "search/embedder_validation.h"

#include <cmath>
#include <limits>
#include <string>

namespace kenning::search {
namespace {

Status CheckDim(size_t got, int expected_dim) {
  if (static_cast<int64_t>(got) == expected_dim) return Status::Ok();
  return InvalidArgumentError("embedding has the wrong dimension: expected " +
                              std::to_string(expected_dim) + " values, got " + std::to_string(got));
}

template <typename T>
Status CheckFinite(std::span<const T> values) {
  for (size_t i = 0; i < values.size(); ++i) {
    T v = values[i];
    if (std::isfinite(v)) continue;
    const char* what = std::isnan(v) ? "NaN" : (v > 0 ? "+Inf" : "-Inf");
    return InvalidArgumentError("embedding value at index " + std::to_string(i) + " is " + what +
                                "; every value must be a finite number");
  }
  return Status::Ok();
}

}  // namespace

Status ValidateEmbedding(std::span<const float> values, int expected_dim) {
  KENNING_RETURN_IF_ERROR(CheckDim(values.size(), expected_dim));
  return CheckFinite(values);
}

StatusOr<Vector> SuppliedEmbedding(std::span<const double> values, int expected_dim) {
  KENNING_RETURN_IF_ERROR(CheckDim(values.size(), expected_dim));
  KENNING_RETURN_IF_ERROR(CheckFinite(values));
  Vector out(static_cast<Eigen::Index>(values.size()));
  constexpr double kMax = std::numeric_limits<float>::max();
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::abs(values[i]) > kMax) {
      return InvalidArgumentError("embedding value at index " + std::to_string(i) + " (" +
                                  std::to_string(values[i]) + ") is outside the float range");
    }
    out[static_cast<Eigen::Index>(i)] = static_cast<float>(values[i]);
  }
  return out;
}

}  // namespace kenning::search
