#ifndef KENNING_REASONING_CA_ZERO_H_
#define KENNING_REASONING_CA_ZERO_H_

#include <cstdint>
#include <string>
#include <vector>

#include "reasoning/memory.h"
#include "reasoning/method.h"

namespace kenning::reasoning {

enum class Verdict { kCompetent, kIncompetent, kUnknown };
const char* VerdictName(Verdict v);

//! CA-zero's answer for one frame.
struct CaZeroResult {
  double p_known = 0;        //!< in [0, 1]; 0 with an empty memory
  bool has_nearest = false;  //!< false with an empty memory
  int64_t nearest_id = 0;    //!< the memory experience that decided
  double distance = 0;       //!< ‖G − h‖ to it, normalised units
  bool nearest_competent = false;
  //! The memory's label in [−1, 1]: ±1 for the deciding experience, the
  //! kernel-weighted vote of the k nearest with competence_k > 1.
  double label = 0;
  double competence = 0;  //!< signed, in [−1, 1]: p_known × label
  Verdict verdict = Verdict::kUnknown;
  //! "memory" (nearest kernel), "environment" (overlap), "calibrated", "none"
  std::string source;
};

//! CA-zero (paper sections 3.3–3.4): P(known) from the memory, signed
//! competence from the labels. `g` are the frame's features (VisualSpace::
//! Features) and `v` its environment distribution (VisualSpace::Neighbourhood),
//! which only KnownMeasure::kEnvironmentOverlap reads (empty or all zero: no
//! overlap). The verdict is incompetent at P(known) ≥ known_threshold and
//! competent at P(known) ≥ ContinueThreshold(method) (the cost of an unsafe
//! continue), else unknown. Thread-safe (pure).
//! With MethodConfig::known_calibration enabled (and `reference_d2`, the
//! frame's squared distances to its nearest reference images, ascending),
//! P(known) is the larger of the calibrated P(competent) and P(not
//! competent), the label is that side's, and the verdict needs
//! ContinueThreshold or StopThreshold (source
//! "calibrated"); the deciding experience is the nearest of that label.
CaZeroResult AssessCaZero(const Memory& memory, const search::Vector& g,
                          const std::vector<double>& v, double kernel_width,
                          const MethodConfig& method, const std::vector<float>& reference_d2);

//! The rule above without the calibration: the nearest kernel, or the
//! environment overlap (how open prompts gather frames that look alike).
CaZeroResult AssessCaZeroRule(const Memory& memory, const search::Vector& g,
                              const std::vector<double>& v, double kernel_width,
                              const MethodConfig& method);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_CA_ZERO_H_
