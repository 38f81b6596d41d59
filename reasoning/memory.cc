#include "reasoning/memory.h"

#include <cmath>

namespace kenning {

StatusOr<Memory> Memory::Build(const VisualSpace& space, const std::vector<Experience>& items) {
  return Memory().With(space, items);
}

StatusOr<Memory> Memory::With(const VisualSpace& space, const std::vector<Experience>& more) const {
  const Eigen::Index d = space.dim();
  const Eigen::Index envs = static_cast<Eigen::Index>(space.environment_count());
  for (const auto& e : more) {
    if (e.raw.size() != d) {
      return InvalidArgumentError("memory experience " + std::to_string(e.id) + " has dimension " +
                                  std::to_string(e.raw.size()) + ", the visual space has " +
                                  std::to_string(d));
    }
  }
  Memory out;
  out.entries_ = entries_;
  out.entries_.insert(out.entries_.end(), more.begin(), more.end());
  const Eigen::Index n_old = static_cast<Eigen::Index>(entries_.size());
  const Eigen::Index n = static_cast<Eigen::Index>(out.entries_.size());
  out.features_.resize(n, d);
  out.sqrt_relatedness_.resize(n, envs);
  if (n_old > 0) {
    out.features_.topRows(n_old) = features_;
    out.sqrt_relatedness_.topRows(n_old) = sqrt_relatedness_;
  }
  for (Eigen::Index i = n_old; i < n; ++i) {
    Vector g = space.Features(out.entries_[i].raw);
    out.features_.row(i) = g.transpose();
    std::vector<double> v = space.Neighbourhood(g);
    for (Eigen::Index e = 0; e < envs; ++e) {
      out.sqrt_relatedness_(i, e) = static_cast<float>(std::sqrt(v[e]));
    }
  }
  out.norms_ = out.features_.rowwise().squaredNorm();
  return out;
}

Memory Memory::WithFeatures(const VisualSpace& space, const Experience& e, const Vector& g,
                            const std::vector<double>& v) const {
  Memory out;
  out.entries_ = entries_;
  out.entries_.push_back(e);
  const Eigen::Index n = static_cast<Eigen::Index>(out.entries_.size());
  const Eigen::Index envs = static_cast<Eigen::Index>(space.environment_count());
  out.features_.resize(n, g.size());
  out.sqrt_relatedness_.resize(n, envs);
  if (n > 1) {
    out.features_.topRows(n - 1) = features_;
    out.sqrt_relatedness_.topRows(n - 1) = sqrt_relatedness_;
  }
  out.features_.row(n - 1) = g.transpose();
  for (Eigen::Index k = 0; k < envs; ++k) {
    out.sqrt_relatedness_(n - 1, k) = static_cast<float>(std::sqrt(v[static_cast<size_t>(k)]));
  }
  out.norms_ = out.features_.rowwise().squaredNorm();
  return out;
}

}  // namespace kenning
