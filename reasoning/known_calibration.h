#ifndef KENNING_REASONING_KNOWN_CALIBRATION_H_
#define KENNING_REASONING_KNOWN_CALIBRATION_H_

#include <array>
#include <vector>

#include "base/status_or.h"
#include "reasoning/memory.h"
#include "reasoning/method.h"

namespace kenning::reasoning {

//! The terms of CA-zero's calibrated model (MethodConfig::known_calibration)
//! for one frame and one label L (competent or not). Every term is bounded
//! and 0 without evidence, so a frame unlike everything the memory holds
//! gets the intercept's probability, never a confident one:
//!   0 1 (intercept)
//!   1 exp(−d²/S*²), d the distance to the nearest memory of label L
//!     (0 when none is among the 16 nearest memories)
//!   2 the same for the other label
//!   3 exp(−d²/S*²) to the nearest reference image
//!   4 exp(−4 d²/S*²) to the nearest memory of label L (the kernel at S*/2)
//!   5 1 when the memory holds the other label at all
//!   6 log(1 + memories of label L)
//!   7 transfer: Σ_e v_e · M_L,e / (M_L,e + M_other,e + 1), v the frame's
//!     environment distribution and M the memory's summed distributions
//!   8 the best environment overlap with a memory of label L (0: none)
//!   (7 and 8 are 0 for the competent side: an environment shared with a
//!   competent answer is never evidence enough to go on, since environments
//!   the references do not show spread over the same reference ones)
//!   9 the same with the other label
//!  10 label L's kernel share among the frame's 20 nearest of the nearest
//!     reference images and memories together, at width 0.6 S*, times
//!     exp(−d²/S*²) to the nearest of them (0 far from everything)
//!  11 the same for the other label
inline constexpr int kKnownCalibrationTerms = 12;
using KnownTerms = std::array<double, kKnownCalibrationTerms>;

//! Both labels' terms of a frame: [0] for competent, [1] for not competent.
//! `v` the frame's neighbourhood, `reference_d2` its squared distances to the
//! nearest reference images (VisualSpace::Distributions), `kernel_width` S*.
//! The memory is not empty. The environment terms (transfer, overlap with
//! the label) are 0 for the competent side unless `competent_environments`
//! and both labels have been answered (KnownCalibration). `nearest`, when
//! given, receives the 16 nearest memories the terms were computed from,
//! nearest first.
std::array<KnownTerms, 2> KnownCalibrationTermsOf(const Memory& memory, const search::Vector& g,
                                                  const std::vector<double>& v,
                                                  const std::vector<float>& reference_d2,
                                                  double kernel_width, bool competent_environments,
                                                  std::vector<Memory::Match>* nearest = nullptr);

//! σ(weights · terms); 0 for weights of the wrong size.
double KnownProbability(const std::vector<double>& weights, const KnownTerms& terms);

//! One training example: a label's terms and whether the truth is that label.
struct KnownExample {
  KnownTerms terms{};
  bool truth = false;
  double weight = 1;  //!< its share of the likelihood
};

//! Logistic regression by Newton's method (iteratively reweighted least
//! squares) with an L2 penalty `ridge` on every weight: the weights that
//! maximise the penalised likelihood of the examples, each counted by its
//! weight. InvalidArgument
//! without examples of both outcomes.
StatusOr<std::vector<double>> FitKnownCalibration(const std::vector<KnownExample>& examples,
                                                  double ridge = 1e-3);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_KNOWN_CALIBRATION_H_
