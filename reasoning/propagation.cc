#include "reasoning/propagation.h"

#include <cmath>

namespace kenning::reasoning {

std::vector<std::optional<bool>> Propagate(const std::vector<search::Vector>& observations,
                                           const std::optional<Endpoint>& previous,
                                           const Endpoint& current, double kernel_width,
                                           double known_threshold) {
  std::vector<std::optional<bool>> labels;
  labels.reserve(observations.size());
  const double s2 = kernel_width * kernel_width;
  for (const search::Vector& o : observations) {
    const double to_current = (o - current.g).squaredNorm();
    if (previous.has_value()) {
      const double to_previous = (o - previous->g).squaredNorm();
      labels.push_back(to_previous < to_current ? previous->competent : current.competent);
    } else if (std::exp(-to_current / s2) >= known_threshold) {
      labels.push_back(current.competent);
    } else {
      labels.push_back(std::nullopt);
    }
  }
  return labels;
}

}  // namespace kenning::reasoning
