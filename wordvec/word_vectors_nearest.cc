// WordVectors::Nearest: exact cosine search over the whole vocabulary.

#include <algorithm>
#include <cmath>
#include <future>
#include <queue>

#include "base/cores.h"
#include "wordvec/word_vectors.h"

namespace kenning::wordvec {
namespace {

// Rows per matrix-vector product: 4096 x 300 floats = 4.7 MiB, a few blocks
// of which stay in the L2/L3 caches while scores are ranked.
constexpr size_t kBlockRows = 4096;
// Vocabularies of at least this many floats (16 MiB) are scanned by up to
// kMaxThreads threads, each over its own range of blocks.
constexpr size_t kParallelFloats = size_t{4} << 20;
constexpr size_t kMaxThreads = 4;

struct WorseFirst {
  bool operator()(const Neighbor& a, const Neighbor& b) const {
    return a.similarity > b.similarity || (a.similarity == b.similarity && a.index < b.index);
  }
};

// The best `k` of rows [begin, end), best first (ties: lower index first).
std::vector<Neighbor> ScanRows(const float* matrix, const float* norms, size_t dim, size_t begin,
                               size_t end, const search::Vector& unit, size_t k,
                               std::span<const size_t> exclude) {
  // A min-heap of the best k so far: top() is the worst kept.
  std::priority_queue<Neighbor, std::vector<Neighbor>, WorseFirst> best;
  Eigen::VectorXf scores(static_cast<Eigen::Index>(kBlockRows));
  for (size_t start = begin; start < end && k > 0; start += kBlockRows) {
    const size_t rows = std::min(kBlockRows, end - start);
    search::MatrixView block(matrix + start * dim, static_cast<Eigen::Index>(rows),
                             static_cast<Eigen::Index>(dim));
    scores.head(static_cast<Eigen::Index>(rows)).noalias() = block * unit;
    for (size_t r = 0; r < rows; ++r) {
      const float n = norms[start + r];
      if (n <= 0.0f) continue;
      const float similarity = scores[static_cast<Eigen::Index>(r)] / n;
      if (best.size() == k && !(similarity > best.top().similarity)) continue;
      const size_t index = start + r;
      if (std::find(exclude.begin(), exclude.end(), index) != exclude.end()) continue;
      if (best.size() == k) best.pop();
      best.push({index, std::clamp(similarity, -1.0f, 1.0f)});
    }
  }
  std::vector<Neighbor> out(best.size());
  for (size_t i = out.size(); i-- > 0;) {
    out[i] = best.top();
    best.pop();
  }
  return out;
}

}  // namespace

StatusOr<std::vector<Neighbor>> WordVectors::Nearest(const search::Vector& query, size_t k,
                                                     std::span<const size_t> exclude) const {
  if (static_cast<size_t>(query.size()) != dim()) {
    return InvalidArgumentError("query has " + std::to_string(query.size()) +
                                " values but the vectors have " + std::to_string(dim()));
  }
  float query_norm = query.norm();
  if (!std::isfinite(query_norm) || query_norm == 0.0f) {
    return InvalidArgumentError("the query vector is zero or not finite; cosine is undefined");
  }
  const search::Vector unit = query / query_norm;
  k = std::min(k, size());
  size_t parts = 1;
  if (size() * dim() >= kParallelFloats) {
    parts = std::min<size_t>(static_cast<size_t>(Cores()), kMaxThreads);
  }
  // Row ranges of whole blocks; the last one runs on this thread.
  const size_t blocks = (size() + kBlockRows - 1) / kBlockRows;
  std::vector<std::future<std::vector<Neighbor>>> others;
  std::vector<Neighbor> merged;
  for (size_t p = 0; p < parts; ++p) {
    const size_t begin = std::min(size(), blocks * p / parts * kBlockRows);
    const size_t end = std::min(size(), blocks * (p + 1) / parts * kBlockRows);
    auto scan = [this, begin, end, &unit, k, exclude] {
      return ScanRows(view_.matrix, view_.norms, dim(), begin, end, unit, k, exclude);
    };
    if (p + 1 < parts) {
      others.push_back(std::async(std::launch::async, scan));
    } else {
      merged = scan();
    }
  }
  for (auto& other : others) {
    std::vector<Neighbor> part = other.get();
    merged.insert(merged.end(), part.begin(), part.end());
  }
  std::sort(merged.begin(), merged.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.similarity > b.similarity || (a.similarity == b.similarity && a.index < b.index);
  });
  if (merged.size() > k) merged.resize(k);
  return merged;
}

}  // namespace kenning::wordvec
