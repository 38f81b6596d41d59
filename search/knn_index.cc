#include "search/knn_index.h"

namespace kenning::search {

StatusOr<std::unique_ptr<KnnIndex>> KnnIndex::Create(Matrix base, const KnnIndexOptions& options) {
  std::unique_ptr<KnnIndex> index(new KnnIndex());
  index->size_ = static_cast<int>(base.rows());
  index->threads_ = options.threads;
  if (base.rows() > options.approximate_above) {
    KENNING_ASSIGN_OR_RETURN(index->hnsw_, HnswIndex::Build(base, options.hnsw));
  } else {
    KENNING_ASSIGN_OR_RETURN(ExactKnnIndex exact, ExactKnnIndex::Create(std::move(base)));
    index->exact_.emplace(std::move(exact));
  }
  return index;
}

StatusOr<KnnResult> KnnIndex::Search(const Matrix& queries, int k, bool exclude_self) const {
  if (hnsw_) return hnsw_->Search(queries, k, exclude_self);
  KnnOptions options;
  options.k = k;
  options.exclude_self = exclude_self;
  options.threads = threads_;
  return exact_->Search(queries, options);
}

}  // namespace kenning::search
