#include "reasoning/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace kenning::reasoning {
namespace {

Status CheckBinary(size_t n_scores, const std::vector<bool>& labels, bool need_both) {
  if (n_scores != labels.size()) {
    return InvalidArgumentError("got " + std::to_string(n_scores) + " scores but " +
                                std::to_string(labels.size()) + " labels; give one label a score");
  }
  if (n_scores == 0) return InvalidArgumentError("no scores given");
  if (need_both) {
    size_t pos = std::count(labels.begin(), labels.end(), true);
    if (pos == 0 || pos == labels.size()) {
      return InvalidArgumentError("both classes are needed: got " + std::to_string(pos) +
                                  " positives of " + std::to_string(labels.size()));
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<double> Auroc(const std::vector<double>& scores, const std::vector<bool>& positive) {
  KENNING_RETURN_IF_ERROR(CheckBinary(scores.size(), positive, true));
  // Rank-sum with average ranks for ties.
  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] < scores[b]; });
  double rank_sum_pos = 0;
  size_t n_pos = 0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    double avg_rank = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2.0;
    for (size_t k = i; k < j; ++k) {
      if (positive[order[k]]) {
        rank_sum_pos += avg_rank;
        ++n_pos;
      }
    }
    i = j;
  }
  double n_neg = static_cast<double>(scores.size() - n_pos);
  double u = rank_sum_pos - static_cast<double>(n_pos) * (static_cast<double>(n_pos) + 1) / 2.0;
  return u / (static_cast<double>(n_pos) * n_neg);
}

StatusOr<double> FprAtTpr(const std::vector<double>& scores, const std::vector<bool>& positive,
                          double tpr) {
  KENNING_RETURN_IF_ERROR(CheckBinary(scores.size(), positive, true));
  std::vector<double> pos_scores;
  for (size_t i = 0; i < scores.size(); ++i) {
    if (positive[i]) pos_scores.push_back(scores[i]);
  }
  std::sort(pos_scores.begin(), pos_scores.end(), std::greater<>());
  size_t needed = static_cast<size_t>(std::ceil(tpr * static_cast<double>(pos_scores.size())));
  needed = std::clamp<size_t>(needed, 1, pos_scores.size());
  double threshold = pos_scores[needed - 1];
  size_t fp = 0, negatives = 0;
  for (size_t i = 0; i < scores.size(); ++i) {
    if (positive[i]) continue;
    ++negatives;
    if (scores[i] >= threshold) ++fp;
  }
  return static_cast<double>(fp) / static_cast<double>(negatives);
}

StatusOr<double> ExpectedCalibrationError(const std::vector<double>& p,
                                          const std::vector<bool>& outcome, int bins) {
  KENNING_RETURN_IF_ERROR(CheckBinary(p.size(), outcome, false));
  if (bins < 1) return InvalidArgumentError("bins must be at least 1");
  std::vector<double> sum_p(bins, 0), sum_y(bins, 0);
  std::vector<size_t> count(bins, 0);
  for (size_t i = 0; i < p.size(); ++i) {
    if (!(p[i] >= 0 && p[i] <= 1)) {
      return InvalidArgumentError("probability " + std::to_string(i) + " is " +
                                  std::to_string(p[i]) + ", outside [0, 1]");
    }
    int b = std::min(bins - 1, static_cast<int>(p[i] * bins));
    sum_p[b] += p[i];
    sum_y[b] += outcome[i] ? 1 : 0;
    ++count[b];
  }
  double ece = 0;
  for (int b = 0; b < bins; ++b) {
    if (count[b] == 0) continue;
    double n_b = static_cast<double>(count[b]);
    ece += std::abs(sum_p[b] / n_b - sum_y[b] / n_b) * n_b / static_cast<double>(p.size());
  }
  return ece;
}

}  // namespace kenning::reasoning
