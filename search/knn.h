#ifndef KENNING_SEARCH_KNN_H_
#define KENNING_SEARCH_KNN_H_

#include <optional>
#include <vector>

#include "base/status_or.h"
#include "search/types.h"

namespace kenning::search {

//! Row-major int matrix of neighbour indices (n_queries × k).
using IndexMatrix = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

//! k nearest neighbours of every query row, nearest first.
struct KnnResult {
  IndexMatrix indices;       //!< rows of the base; -1 where fewer than k exist
  Matrix squared_distances;  //!< squared L2, ascending per row; +inf where index is -1
};

//! The neighbours of one query, nearest first.
struct Neighbours {
  std::vector<int> indices;
  std::vector<float> squared_distances;
};

struct KnnOptions {
  int k = 1;
  //! Query row i is base row i (a self-join): base row i is never its own
  //! neighbour. This gives the nearest-other-reference distance d(E).
  bool exclude_self = false;
  //! Threads for the neighbour selection; 0 means all hardware threads. The
  //! matrix products use OpenBLAS's own threads (both cores) when linked.
  int threads = 0;
};

//! Exact k-nearest-neighbour search under squared Euclidean distance.
//!
//! Distances come from ||q||² + ||b||² − 2 q·b with blocked matrix products
//! (OpenBLAS sgemm when linked, else Eigen's GEMM) over blocks of 1024
//! queries; the k + 4 best candidates per query are then re-scored as
//! sum((q − b)²) from the differences, so the returned distances carry no
//! cancellation error and near-ties are ordered by the accurate value. Equal
//! distances keep the lower index.
//! Immutable after Create; all methods are const and thread-safe.
class ExactKnnIndex {
 public:
  //! Takes the base (n × d). InvalidArgument if it is empty or holds NaN/Inf.
  static StatusOr<ExactKnnIndex> Create(Matrix base);

  int size() const { return static_cast<int>(base_.rows()); }
  int dim() const { return static_cast<int>(base_.cols()); }
  const Matrix& base() const { return base_; }

  //! All queries (m × d) at once. InvalidArgument on a dimension mismatch,
  //! k < 1, non-finite query values, or exclude_self with m != size().
  StatusOr<KnnResult> Search(const Matrix& queries, const KnnOptions& options) const;

  //! Self-join with exclude_self: each base row's k nearest other rows.
  StatusOr<KnnResult> SearchSelf(int k, int threads = 0) const;

  //! One query: a matrix–vector product (sgemv), no blocking. `exclude` skips
  //! one base row (for leave-one-out).
  StatusOr<Neighbours> SearchOne(const Vector& query, int k,
                                 std::optional<int> exclude = std::nullopt) const;

 private:
  explicit ExactKnnIndex(Matrix base);

  Matrix base_;
  Eigen::VectorXf norms_;  //!< ||b||² per base row
};

//! Squared Euclidean distances between every row of `a` (m × d) and of `b`
//! (n × d): an m × n matrix, from ||a||² + ||b||² − 2ab with one matrix
//! product (OpenBLAS when linked), clamped at 0. For blocks the caller sizes.
Matrix PairwiseSquaredDistances(const Matrix& a, const Matrix& b);

}  // namespace kenning::search

#endif  // KENNING_SEARCH_KNN_H_
