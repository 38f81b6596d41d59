// WordVectors::Nearest: exact cosine search over the whole vocabulary.

#include <algorithm>
#include <cmath>
#include <queue>

#include "embeddings/word_vectors.h"

namespace kenning {
namespace {

// Rows per matrix-vector product: 4096 x 300 floats = 4.7 MiB, a few blocks
// of which stay in the L2/L3 caches while scores are ranked.
constexpr size_t kBlockRows = 4096;

struct WorseFirst {
  bool operator()(const Neighbor& a, const Neighbor& b) const {
    return a.similarity > b.similarity || (a.similarity == b.similarity && a.index < b.index);
  }
};

}  // namespace

StatusOr<std::vector<Neighbor>> WordVectors::Nearest(const Vector& query, size_t k,
                                                     std::span<const size_t> exclude) const {
  if (static_cast<size_t>(query.size()) != dim()) {
    return InvalidArgumentError("query has " + std::to_string(query.size()) +
                                " values but the vectors have " + std::to_string(dim()));
  }
  float query_norm = query.norm();
  if (!std::isfinite(query_norm) || query_norm == 0.0f) {
    return InvalidArgumentError("the query vector is zero or not finite; cosine is undefined");
  }
  const Vector unit = query / query_norm;
  k = std::min(k, size());
  // A min-heap of the best k so far: top() is the worst kept.
  std::priority_queue<Neighbor, std::vector<Neighbor>, WorseFirst> best;
  Eigen::VectorXf scores(static_cast<Eigen::Index>(kBlockRows));
  for (size_t start = 0; start < size() && k > 0; start += kBlockRows) {
    const size_t rows = std::min(kBlockRows, size() - start);
    MatrixView block(view_.matrix + start * dim(), static_cast<Eigen::Index>(rows),
                     static_cast<Eigen::Index>(dim()));
    scores.head(static_cast<Eigen::Index>(rows)).noalias() = block * unit;
    for (size_t r = 0; r < rows; ++r) {
      const float n = view_.norms[start + r];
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

}  // namespace kenning
