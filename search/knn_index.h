#ifndef KENNING_SEARCH_KNN_INDEX_H_
#define KENNING_SEARCH_KNN_INDEX_H_

#include <cstdint>
#include <memory>
#include <optional>

#include "search/hnsw_index.h"
#include "search/knn.h"

namespace kenning::search {

struct KnnIndexOptions {
  //! Bases with more rows than this use the approximate HNSW graph; smaller
  //! ones the exact scan. Exact is ~1 ms per query for 13k × 1280 with
  //! OpenBLAS, so the default keeps exact search up to 100k rows.
  int64_t approximate_above = 100'000;
  HnswOptions hnsw;
  int threads = 0;  //!< for exact batch search; 0 = all cores
};

//! Nearest-neighbour search that is exact for small bases and approximate
//! (HNSW) above a configurable size, behind one interface. Immutable after
//! Create; Search is thread-safe.
class KnnIndex {
 public:
  static StatusOr<std::unique_ptr<KnnIndex>> Create(Matrix base,
                                                    const KnnIndexOptions& options = {});

  bool approximate() const { return hnsw_ != nullptr; }
  int size() const { return size_; }

  //! KnnResult for every query row; see ExactKnnIndex::Search / HnswIndex::Search.
  StatusOr<KnnResult> Search(const Matrix& queries, int k, bool exclude_self = false) const;

 private:
  KnnIndex() = default;

  int size_ = 0;
  int threads_ = 0;
  std::optional<ExactKnnIndex> exact_;
  std::unique_ptr<HnswIndex> hnsw_;
};

}  // namespace kenning::search

#endif  // KENNING_SEARCH_KNN_INDEX_H_
