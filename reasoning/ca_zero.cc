#include "reasoning/ca_zero.h"

#include <algorithm>
#include <cmath>

#include "reasoning/known_calibration.h"

namespace kenning::reasoning {

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kCompetent: return "competent";
    case Verdict::kIncompetent: return "incompetent";
    case Verdict::kUnknown: return "unknown";
  }
  return "unknown";
}

CaZeroResult AssessCaZeroRule(const Memory& memory, const search::Vector& g,
                              const std::vector<double>& v, double kernel_width,
                              const MethodConfig& method) {
  CaZeroResult r;
  r.source = "none";
  if (memory.empty()) return r;
  const double s2 = kernel_width * kernel_width;
  thread_local std::vector<Memory::Match> nearest;
  memory.Nearest(g, std::max(1, method.competence_k), &nearest);
  const Memory::Match& first = nearest.front();
  r.has_nearest = true;
  r.nearest_id = memory.entry(first.index).id;
  r.distance = std::sqrt(first.squared_distance);
  r.p_known = std::exp(-first.squared_distance / s2);
  r.source = "memory";
  size_t decider = first.index;

  if (method.known == KnownMeasure::kEnvironmentOverlap && !v.empty()) {
    thread_local std::vector<float> sqrt_v;
    sqrt_v.assign(v.size(), 0.0f);
    for (size_t e = 0; e < v.size(); ++e) sqrt_v[e] = static_cast<float>(std::sqrt(v[e]));
    // Without overlap_continues the overlap only ever argues for a stop: the
    // memories that are not competent are its only candidates.
    static constexpr bool kNotCompetent = false;
    Memory::Overlap best =
        memory.BestOverlap(sqrt_v.data(), method.overlap_continues ? nullptr : &kNotCompetent);
    double bc = std::min(1.0f, best.coefficient);
    if (bc > r.p_known) {
      r.p_known = bc;
      decider = best.index;
      r.nearest_id = memory.entry(decider).id;
      r.distance = std::sqrt(memory.SquaredDistance(g, decider));
      r.source = "environment";
    }
  }

  double label = memory.entry(decider).competent ? 1.0 : -1.0;
  if (method.competence_k > 1 && r.source == "memory") {
    // Kernel-weighted vote of the k nearest experiences.
    double num = 0, den = 0;
    for (const Memory::Match& m : nearest) {
      // Relative weights: subtract the nearest d² so far frames keep a vote.
      double w = std::exp(-(m.squared_distance - first.squared_distance) / s2);
      num += w * (memory.entry(m.index).competent ? 1.0 : -1.0);
      den += w;
    }
    label = num / den;
  }
  r.nearest_competent = memory.entry(decider).competent;
  r.label = label;
  r.competence = r.p_known * label;
  if (label < 0 && r.p_known >= method.known_threshold) r.verdict = Verdict::kIncompetent;
  // Continuing where the robot is not competent costs more than a question.
  if (label >= 0 && r.p_known >= ContinueThreshold(method)) r.verdict = Verdict::kCompetent;
  return r;
}

CaZeroResult AssessCaZero(const Memory& memory, const search::Vector& g,
                          const std::vector<double>& v, double kernel_width,
                          const MethodConfig& method, const std::vector<float>& reference_d2) {
  const KnownCalibration& calibration = method.known_calibration;
  if (!calibration.enabled || memory.empty() ||
      calibration.weights.size() != static_cast<size_t>(kKnownCalibrationTerms)) {
    return AssessCaZeroRule(memory, g, v, kernel_width, method);
  }
  thread_local std::vector<Memory::Match> nearest;
  const std::array<KnownTerms, 2> terms = KnownCalibrationTermsOf(
      memory, g, v, reference_d2, kernel_width, calibration.competent_environments, &nearest);
  // A label no answer has given yet is not known anywhere: a frame unlike
  // every competent memory is unknown, not incompetent by elimination.
  const double competent =
      memory.LabelCount(true) > 0 ? KnownProbability(calibration.weights, terms[0]) : 0.0;
  const double not_competent =
      memory.LabelCount(false) > 0 ? KnownProbability(calibration.weights, terms[1]) : 0.0;
  const bool side = competent >= not_competent;
  CaZeroResult r;
  r.source = "calibrated";
  r.has_nearest = true;
  r.p_known = side ? competent : not_competent;
  r.label = side ? 1.0 : -1.0;
  r.competence = r.p_known * r.label;
  if (side && competent >= ContinueThreshold(method)) r.verdict = Verdict::kCompetent;
  if (!side && not_competent >= StopThreshold(method)) r.verdict = Verdict::kIncompetent;
  // The explanation names the nearest experience of the side that won (the
  // nearest of all when none of its label is among the 16 nearest).
  const Memory::Match* decider = &nearest.front();
  for (const Memory::Match& m : nearest) {
    if (memory.entry(m.index).competent == side) {
      decider = &m;
      break;
    }
  }
  r.nearest_id = memory.entry(decider->index).id;
  r.distance = std::sqrt(decider->squared_distance);
  r.nearest_competent = memory.entry(decider->index).competent;
  return r;
}

}  // namespace kenning::reasoning
