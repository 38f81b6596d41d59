#include "reasoning/ca_zero.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace kenning {

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kCompetent: return "competent";
    case Verdict::kIncompetent: return "incompetent";
    case Verdict::kUnknown: return "unknown";
  }
  return "unknown";
}

CaZeroResult AssessCaZero(const Memory& memory, const Vector& g, const std::vector<double>& v,
                          double kernel_width, const MethodConfig& method) {
  CaZeroResult r;
  r.source = "none";
  if (memory.empty()) return r;
  const double s2 = kernel_width * kernel_width;
  Eigen::VectorXf d2 =
      (memory.norms().array() - 2.0f * (memory.features() * g).array() + g.squaredNorm())
          .max(0.0f)
          .matrix();
  Eigen::Index nearest = 0;
  d2.minCoeff(&nearest);
  r.has_nearest = true;
  r.nearest_id = memory.entry(nearest).id;
  r.distance = std::sqrt(d2[nearest]);
  r.p_known = std::exp(-d2[nearest] / s2);
  r.source = "memory";
  size_t decider = static_cast<size_t>(nearest);

  if (method.known == KnownMeasure::kEnvironmentOverlap && !v.empty()) {
    Eigen::VectorXf sqrt_v(static_cast<Eigen::Index>(v.size()));
    for (size_t e = 0; e < v.size(); ++e) sqrt_v[e] = static_cast<float>(std::sqrt(v[e]));
    Eigen::VectorXf overlap = memory.sqrt_relatedness() * sqrt_v;
    Eigen::Index best = 0;
    double bc = std::min(1.0f, overlap.maxCoeff(&best));
    if (bc > r.p_known) {
      r.p_known = bc;
      decider = static_cast<size_t>(best);
      r.nearest_id = memory.entry(decider).id;
      r.distance = std::sqrt(d2[best]);
      r.source = "environment";
    }
  }

  double label = memory.entry(decider).competent ? 1.0 : -1.0;
  if (method.competence_k > 1 && r.source == "memory") {
    // Kernel-weighted vote of the k nearest experiences.
    std::vector<Eigen::Index> order(static_cast<size_t>(d2.size()));
    std::iota(order.begin(), order.end(), 0);
    size_t k = std::min<size_t>(static_cast<size_t>(method.competence_k), order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<long>(k), order.end(),
                      [&](Eigen::Index a, Eigen::Index b) { return d2[a] < d2[b]; });
    double num = 0, den = 0;
    for (size_t i = 0; i < k; ++i) {
      // Relative weights: subtract the nearest d² so far frames keep a vote.
      double w = std::exp(-(d2[order[i]] - d2[order[0]]) / s2);
      num += w * (memory.entry(static_cast<size_t>(order[i])).competent ? 1.0 : -1.0);
      den += w;
    }
    label = num / den;
  }
  r.nearest_competent = memory.entry(decider).competent;
  r.competence = r.p_known * label;
  if (r.p_known >= method.known_threshold) {
    r.verdict = label >= 0 ? Verdict::kCompetent : Verdict::kIncompetent;
  }
  return r;
}

}  // namespace kenning
