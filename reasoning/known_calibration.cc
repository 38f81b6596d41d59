#include "reasoning/known_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace kenning::reasoning {
namespace {

constexpr int kNearestMemories = 16;
constexpr size_t kNeighbours = 20;
constexpr double kShareFraction = 0.6;

double Sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

}  // namespace

std::array<KnownTerms, 2> KnownCalibrationTermsOf(const Memory& memory, const search::Vector& g,
                                                  const std::vector<double>& v,
                                                  const std::vector<float>& reference_d2,
                                                  double kernel_width, bool competent_environments,
                                                  std::vector<Memory::Match>* nearest_out) {
  const double s2 = kernel_width * kernel_width;
  thread_local std::vector<Memory::Match> own;
  std::vector<Memory::Match>& nearest = nearest_out ? *nearest_out : own;
  memory.Nearest(g, kNearestMemories, &nearest);
  const double c =
      reference_d2.empty() ? std::numeric_limits<double>::infinity() : reference_d2.front() / s2;

  // The frame's 20 nearest among the nearest references and memories.
  struct Neighbour {
    double d2;
    int label;  // -1 reference, 0 not competent, 1 competent
  };
  thread_local std::vector<Neighbour> pool;
  pool.clear();
  for (float d2 : reference_d2) pool.push_back({d2 / s2, -1});
  for (const Memory::Match& m : nearest) {
    pool.push_back({m.squared_distance / s2, memory.entry(m.index).competent ? 1 : 0});
  }
  const size_t take = std::min(kNeighbours, pool.size());
  std::partial_sort(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(take), pool.end(),
                    [](const Neighbour& x, const Neighbour& y) { return x.d2 < y.d2; });
  double share[2] = {0, 0}, total = 0;
  const double inverse = 1.0 / (kShareFraction * kShareFraction);
  for (size_t i = 0; i < take; ++i) {
    const double w = std::exp(-(pool[i].d2 - pool[0].d2) * inverse);
    total += w;
    if (pool[i].label >= 0) share[pool[i].label] += w;
  }
  // Scaled by the nearest neighbour's kernel: a frame far from everything
  // has no neighbours to share, whichever of them happens to be the nearest.
  if (total > 0) {
    const double near = std::exp(-pool[0].d2);
    share[0] *= near / total;
    share[1] *= near / total;
  }

  thread_local std::vector<float> sqrt_v;
  sqrt_v.resize(v.size());
  for (size_t e = 0; e < v.size(); ++e) sqrt_v[e] = static_cast<float>(std::sqrt(v[e]));
  double overlap[2] = {0, 0};
  for (int label = 0; label < 2; ++label) {
    if (memory.LabelCount(label == 1) == 0 || v.empty()) continue;
    const bool competent = label == 1;
    overlap[label] = std::clamp(
        static_cast<double>(memory.BestOverlap(sqrt_v.data(), &competent).coefficient), 0.0, 1.0);
  }

  // Each label's nearest memory among the 16, in units of S*² (infinite
  // when none is there: its kernels are 0).
  double nearest_of[2] = {std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity()};
  for (const Memory::Match& m : nearest) {
    double& d2 = nearest_of[memory.entry(m.index).competent ? 1 : 0];
    d2 = std::min(d2, m.squared_distance / s2);
  }

  // The transfer of the answers' environments to each label; the competent
  // side's only where it is used (below).
  const bool both = memory.LabelCount(true) > 0 && memory.LabelCount(false) > 0;
  const bool competent_transfer = competent_environments && both;
  double transfer[2] = {0, 0};
  const std::vector<double>& stops = memory.LabelMass(false);
  const std::vector<double>& goes = memory.LabelMass(true);
  for (size_t e = 0; e < v.size() && e < stops.size() && e < goes.size(); ++e) {
    const double mass = stops[e] + goes[e] + 1.0;
    transfer[0] += v[e] * stops[e] / mass;
    if (competent_transfer) transfer[1] += v[e] * goes[e] / mass;
  }

  std::array<KnownTerms, 2> out{};
  for (int side = 0; side < 2; ++side) {
    const bool competent = side == 0;
    const int label = competent ? 1 : 0, other = 1 - label;
    KnownTerms& t = out[static_cast<size_t>(side)];
    t[0] = 1;
    t[1] = std::exp(-nearest_of[label]);
    t[2] = std::exp(-nearest_of[other]);
    t[3] = std::exp(-c);
    t[4] = std::exp(-4.0 * nearest_of[label]);
    t[5] = memory.LabelCount(!competent) > 0 ? 1 : 0;
    t[6] = std::log1p(static_cast<double>(memory.LabelCount(competent)));
    // Environment-level evidence argues for a stop: two environments the
    // references do not show spread over the same reference environments, so
    // going on needs visual nearness to a competent memory. With
    // competent_environments it argues for going on as well once both labels
    // are answered (a frame then lies between answers of both).
    const bool environments = !competent || competent_transfer;
    t[7] = environments ? transfer[label] : 0.0;
    t[8] = environments ? overlap[label] : 0.0;
    t[9] = overlap[other];
    t[10] = share[label];
    t[11] = share[other];
  }
  return out;
}

double KnownProbability(const std::vector<double>& weights, const KnownTerms& terms) {
  if (weights.size() != terms.size()) return 0;
  double z = 0;
  for (size_t i = 0; i < terms.size(); ++i) z += weights[i] * terms[i];
  return Sigmoid(z);
}

StatusOr<std::vector<double>> FitKnownCalibration(const std::vector<KnownExample>& examples,
                                                  double ridge) {
  size_t positives = 0;
  for (const KnownExample& e : examples) positives += e.truth ? 1 : 0;
  if (positives == 0 || positives == examples.size()) {
    return InvalidArgumentError("fitting CA-zero's calibration needs frames of both outcomes (" +
                                std::to_string(positives) + " of " +
                                std::to_string(examples.size()) + " true)");
  }
  constexpr int n = kKnownCalibrationTerms;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::VectorXd gradient = ridge * w;
    Eigen::MatrixXd hessian = ridge * Eigen::MatrixXd::Identity(n, n);
    for (const KnownExample& e : examples) {
      const Eigen::Map<const Eigen::VectorXd> x(e.terms.data(), n);
      const double p = Sigmoid(w.dot(x));
      gradient += e.weight * (p - (e.truth ? 1.0 : 0.0)) * x;
      hessian.selfadjointView<Eigen::Lower>().rankUpdate(x, e.weight * p * (1 - p));
    }
    hessian.triangularView<Eigen::StrictlyUpper>() = hessian.transpose();
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    w -= step;
    if (step.norm() < 1e-9 * (1 + w.norm())) break;
  }
  return std::vector<double>(w.data(), w.data() + n);
}

}  // namespace kenning::reasoning
