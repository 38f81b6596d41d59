#include "search/knn.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

#ifdef KENNING_HAVE_OPENBLAS
#include <cblas.h>
#endif

#include "base/cores.h"

namespace kenning::search {
namespace {

constexpr int kQueryBlock = 1024;  // query rows per matrix product
constexpr float kInf = std::numeric_limits<float>::infinity();

// C (m × n) = A (m × d) · B (n × d)ᵀ, all row-major and contiguous.
void ProductWithTranspose(const float* a, int m, const float* b, int n, int d, float* c) {
#ifdef KENNING_HAVE_OPENBLAS
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, m, n, d, 1.0f, a, d, b, d, 0.0f, c, n);
#else
  Eigen::Map<const Matrix> am(a, m, d), bm(b, n, d);
  Eigen::Map<Matrix> cm(c, m, n);
  cm.noalias() = am * bm.transpose();
#endif
}

// Runs fn(begin, end) on `threads` contiguous chunks of [0, n).
template <typename Fn>
void ParallelFor(int n, int threads, Fn fn) {
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    fn(0, n);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    int begin = static_cast<int>(static_cast<int64_t>(n) * t / threads);
    int end = static_cast<int>(static_cast<int64_t>(n) * (t + 1) / threads);
    pool.emplace_back([=] { fn(begin, end); });
  }
  for (auto& th : pool) th.join();
}

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return Cores();
}

// The m smallest (score, index) pairs seen, ascending; ties keep the lower
// index because candidates arrive in index order and only strictly smaller
// scores displace.
class TopM {
 public:
  explicit TopM(int m) : score_(m, kInf), index_(m, -1) {}
  float worst() const { return score_.back(); }
  void Offer(float score, int index) {
    if (!(score < score_.back())) return;
    int pos = static_cast<int>(score_.size()) - 1;
    while (pos > 0 && score < score_[pos - 1]) {
      score_[pos] = score_[pos - 1];
      index_[pos] = index_[pos - 1];
      --pos;
    }
    score_[pos] = score;
    index_[pos] = index;
  }
  const std::vector<int>& indices() const { return index_; }

 private:
  std::vector<float> score_;
  std::vector<int> index_;
};

// Re-scores candidates as sum((q − b)²), computed from the differences (no
// cancellation), and writes the k best into the output row.
void Refine(const Matrix& base, const float* query, const std::vector<int>& candidates, int k,
            int* out_index, float* out_distance) {
  std::vector<std::pair<float, int>> exact;
  const Eigen::Index d = base.cols();
  Eigen::Map<const Eigen::RowVectorXf> q(query, d);
  for (int c : candidates) {
    if (c >= 0) exact.emplace_back((q - base.row(c)).squaredNorm(), c);
  }
  std::sort(exact.begin(), exact.end());
  for (int i = 0; i < k; ++i) {
    bool have = i < static_cast<int>(exact.size());
    out_index[i] = have ? exact[i].second : -1;
    out_distance[i] = have ? exact[i].first : kInf;
  }
}

// Candidates re-scored per query: the GEMM ranking can only swap neighbours
// whose distances differ by less than its rounding error (~1e-6 relative), so
// a few spares beyond k suffice.
int CandidateCount(int k, int n) { return std::min(n, k + 4); }

Status CheckFinite(const Matrix& m, const char* what) {
  if (m.allFinite()) return Status::Ok();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) {
        return InvalidArgumentError(std::string(what) + " row " + std::to_string(r) + " has a " +
                                    (std::isnan(m(r, c)) ? "NaN" : "infinite") +
                                    " value at index " + std::to_string(c));
      }
    }
  }
  return Status::Ok();
}

}  // namespace

ExactKnnIndex::ExactKnnIndex(Matrix base) : base_(std::move(base)) {
  norms_ = base_.rowwise().squaredNorm();
}

StatusOr<ExactKnnIndex> ExactKnnIndex::Create(Matrix base) {
  if (base.rows() == 0 || base.cols() == 0) {
    return InvalidArgumentError("kNN base is empty (" + std::to_string(base.rows()) + " × " +
                                std::to_string(base.cols()) + "); add reference vectors first");
  }
  KENNING_RETURN_IF_ERROR(CheckFinite(base, "kNN base"));
  return ExactKnnIndex(std::move(base));
}

StatusOr<KnnResult> ExactKnnIndex::Search(const Matrix& queries, const KnnOptions& options) const {
  const int k = options.k, n = size(), m = static_cast<int>(queries.rows());
  if (k < 1) return InvalidArgumentError("k must be at least 1, got " + std::to_string(k));
  if (queries.cols() != base_.cols()) {
    return InvalidArgumentError("query dimension " + std::to_string(queries.cols()) +
                                " does not match the base dimension " + std::to_string(dim()));
  }
  if (options.exclude_self && m != n) {
    return InvalidArgumentError("exclude_self needs the queries to be the base itself (" +
                                std::to_string(m) + " queries, " + std::to_string(n) + " rows)");
  }
  KENNING_RETURN_IF_ERROR(CheckFinite(queries, "query"));

  KnnResult result;
  result.indices.resize(m, k);
  result.squared_distances.resize(m, k);
  const int threads = ResolveThreads(options.threads);
  const int available = options.exclude_self ? n - 1 : n;
  const int candidates = CandidateCount(k, std::max(available, 1));
  Matrix products(std::min(kQueryBlock, std::max(m, 1)), n);
  for (int start = 0; start < m; start += kQueryBlock) {
    const int rows = std::min(kQueryBlock, m - start);
    ProductWithTranspose(queries.row(start).data(), rows, base_.data(), n, dim(), products.data());
    ParallelFor(rows, threads, [&](int begin, int end) {
      for (int r = begin; r < end; ++r) {
        const int q = start + r;
        const float* g = products.row(r).data();
        TopM top(candidates);
        // ||q||² is the same for every candidate of this query: rank by
        // ||b||² − 2 q·b.
        for (int j = 0; j < n; ++j) {
          if (options.exclude_self && j == q) continue;
          top.Offer(norms_[j] - 2.0f * g[j], j);
        }
        Refine(base_, queries.row(q).data(), top.indices(), k, result.indices.row(q).data(),
               result.squared_distances.row(q).data());
      }
    });
  }
  return result;
}

StatusOr<KnnResult> ExactKnnIndex::SearchSelf(int k, int threads) const {
  KnnOptions options;
  options.k = k;
  options.exclude_self = true;
  options.threads = threads;
  return Search(base_, options);
}

Matrix PairwiseSquaredDistances(const Matrix& a, const Matrix& b) {
  Matrix out(a.rows(), b.rows());
  if (a.rows() == 0 || b.rows() == 0) return out;
  ProductWithTranspose(a.data(), static_cast<int>(a.rows()), b.data(), static_cast<int>(b.rows()),
                       static_cast<int>(a.cols()), out.data());
  Eigen::VectorXf na = a.rowwise().squaredNorm(), nb = b.rowwise().squaredNorm();
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    for (Eigen::Index j = 0; j < out.cols(); ++j) {
      out(i, j) = std::max(0.0f, na[i] + nb[j] - 2.0f * out(i, j));
    }
  }
  return out;
}

StatusOr<Neighbours> ExactKnnIndex::SearchOne(const Vector& query, int k,
                                              std::optional<int> exclude) const {
  if (k < 1) return InvalidArgumentError("k must be at least 1, got " + std::to_string(k));
  if (query.size() != base_.cols()) {
    return InvalidArgumentError("query dimension " + std::to_string(query.size()) +
                                " does not match the base dimension " + std::to_string(dim()));
  }
  if (!query.allFinite()) return InvalidArgumentError("query has a NaN or infinite value");
  const int n = size();
  Eigen::VectorXf g(n);
#ifdef KENNING_HAVE_OPENBLAS
  cblas_sgemv(CblasRowMajor, CblasNoTrans, n, dim(), 1.0f, base_.data(), dim(), query.data(), 1,
              0.0f, g.data(), 1);
#else
  g.noalias() = base_ * query;
#endif
  TopM top(CandidateCount(k, n));
  for (int j = 0; j < n; ++j) {
    if (exclude && j == *exclude) continue;
    top.Offer(norms_[j] - 2.0f * g[j], j);
  }
  Neighbours out;
  out.indices.resize(k);
  out.squared_distances.resize(k);
  Refine(base_, query.data(), top.indices(), k, out.indices.data(), out.squared_distances.data());
  while (!out.indices.empty() && out.indices.back() < 0) {
    out.indices.pop_back();
    out.squared_distances.pop_back();
  }
  return out;
}

}  // namespace kenning::search
