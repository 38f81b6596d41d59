#include "search/smallest.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace kenning::search {
namespace {

using Entry = std::pair<float, Eigen::Index>;  // ordered by value, then index

constexpr Eigen::Index kSample = 256;

// Smallest for 0 < k <= n, candidate j at index(j).
template <typename IndexOf>
float Select(const float* values, Eigen::Index n, Eigen::Index k, const IndexOf& index,
             std::vector<Eigen::Index>* order) {
  float bound = std::numeric_limits<float>::infinity();
  if (n >= 16 * k && n >= 4 * kSample) {
    // The sample's r-th smallest, r/256 ≈ 2k/n: about 2k of the n lie at
    // or below it.
    thread_local std::vector<float> sample_buffer;
    sample_buffer.resize(kSample);
    float* sample = sample_buffer.data();
    for (Eigen::Index s = 0; s < kSample; ++s) sample[s] = values[index(s * n / kSample)];
    const Eigen::Index rank = std::min(kSample - 1, (2 * k * kSample + n - 1) / n);
    std::nth_element(sample, sample + rank, sample + kSample);
    bound = sample[rank];
  }
  thread_local std::vector<Entry> kept_buffer;
  if (kept_buffer.size() < static_cast<size_t>(n)) kept_buffer.resize(static_cast<size_t>(n));
  Entry* const kept = kept_buffer.data();
  Eigen::Index count = 0;
  auto keep = [&](float below) {
    count = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Index i = index(j);
      kept[count] = {values[i], i};
      count += values[i] <= below;
    }
  };
  keep(bound);
  // Every value not kept exceeds the bound, and k kept ones do not: the k
  // smallest are among the kept. Fewer than k: the sample misled, keep all.
  if (count < k) keep(std::numeric_limits<float>::infinity());
  std::nth_element(kept, kept + (k - 1), kept + count);
  const float kth = kept[k - 1].first;
  std::sort(kept, kept + k, [kth](const Entry& a, const Entry& b) {
    const bool a_tie = a.first == kth, b_tie = b.first == kth;
    return a_tie != b_tie ? b_tie : a.second < b.second;
  });
  for (Eigen::Index j = 0; j < k; ++j) order->push_back(kept[j].second);
  return kth;
}

}  // namespace

float Smallest(const float* values, const Eigen::Index* candidates, Eigen::Index n, Eigen::Index k,
               std::vector<Eigen::Index>* order) {
  order->clear();
  k = std::min(k, n);
  if (k <= 0) return 0.0f;
  const auto all = [](Eigen::Index j) { return j; };
  const auto listed = [candidates](Eigen::Index j) { return candidates[j]; };
  return candidates ? Select(values, n, k, listed, order) : Select(values, n, k, all, order);
}

}  // namespace kenning::search
