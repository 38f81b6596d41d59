#ifndef KENNING_SEARCH_HNSW_INDEX_H_
#define KENNING_SEARCH_HNSW_INDEX_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "base/status_or.h"
#include "search/knn.h"
#include "search/types.h"

namespace kenning::search {

struct HnswOptions {
  int m = 16;                 //!< graph degree (hnswlib M)
  int ef_construction = 200;  //!< build-time candidate list
  int ef_search = 64;         //!< query-time candidate list (raised to k when smaller)
  int threads = 0;            //!< build and batch-search threads; 0 = all cores
  uint64_t seed = 100;
  //! When it becomes true during Build, the build stops with Unavailable
  //! (a build over 10^6 rows takes minutes; a shutdown should not wait).
  const std::atomic<bool>* cancel = nullptr;
};

//! Approximate nearest neighbours under squared L2: a hierarchical navigable
//! small-world graph (hnswlib, header-only, Debian libhnswlib-dev 0.6.2).
//! Results have the KnnResult contract, but a returned neighbour may not be
//! the true nearest; measure recall against ExactKnnIndex before relying on
//! it (tests/references/knn_hnsw_test.cc). Immutable after Build; Search is
//! thread-safe.
class HnswIndex {
 public:
  //! Builds the graph over the rows of `base` (copied). InvalidArgument for an
  //! empty base, NaN/Inf, or bad options.
  static StatusOr<std::unique_ptr<HnswIndex>> Build(const Matrix& base,
                                                    const HnswOptions& options = {});
  //! The same over `n` rows of dimension `dim` that `row(i)` points to, for
  //! bases not held in one Matrix. Each pointer need only stay valid until
  //! the next call of `row` on the same thread (rows may be widened into a
  //! thread-local buffer): the graph copies a row as soon as it has it.
  static StatusOr<std::unique_ptr<HnswIndex>> Build(int64_t n, int dim,
                                                    const std::function<const float*(int64_t)>& row,
                                                    const HnswOptions& options = {});
  ~HnswIndex();

  int size() const { return size_; }
  int dim() const { return dim_; }

  //! k approximate neighbours per query; with `exclude_self`, query row i is
  //! base row i and is dropped from its own result.
  StatusOr<KnnResult> Search(const Matrix& queries, int k, bool exclude_self = false) const;

  //! One query (dim() floats) on the calling thread: up to k neighbours,
  //! nearest first. No validation (the hot path; the caller checks the query).
  Neighbours SearchOne(const float* query, int k) const;

 private:
  struct Impl;
  HnswIndex(std::unique_ptr<Impl> impl, int size, int dim, HnswOptions options);

  std::unique_ptr<Impl> impl_;
  int size_, dim_;
  HnswOptions options_;
};

}  // namespace kenning::search

#endif  // KENNING_SEARCH_HNSW_INDEX_H_
