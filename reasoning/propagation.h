#ifndef KENNING_REASONING_PROPAGATION_H_
#define KENNING_REASONING_PROPAGATION_H_

#include <optional>
#include <vector>

#include "search/types.h"

namespace kenning::reasoning {

//! A frame whose label is known: an answered prompt, or a frame CA-zero knew
//! confidently. Features in the visual space's units.
struct Endpoint {
  search::Vector g;
  bool competent = false;
};

//! Slowly varying environments (paper 3.4): every observation made between
//! two endpoints takes the label of the endpoint it is nearer to (ties go to
//! `current`, the newer answer). Without a `previous` endpoint only the
//! observations that `current` itself would know (exp(−d²/S²) ≥
//! `known_threshold`) are labelled; the rest stay nullopt.
std::vector<std::optional<bool>> Propagate(const std::vector<search::Vector>& observations,
                                           const std::optional<Endpoint>& previous,
                                           const Endpoint& current, double kernel_width,
                                           double known_threshold);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_PROPAGATION_H_
