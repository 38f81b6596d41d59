#include "search/hnsw_index.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <string>
#include <thread>
#include <vector>

// hnswlib defines non-inline functions in its headers: include it in this one
// file only.
// hnswlib 0.6.2's SSE prefetches read one link past the end of a list
// (harmless on hardware, an AddressSanitizer report); the sanitizer build
// uses its plain loops instead. GCC says ASan with __SANITIZE_ADDRESS__,
// clang 14 only through __has_feature.
#if defined(__SANITIZE_ADDRESS__) && !defined(NO_MANUAL_VECTORIZATION)
#define NO_MANUAL_VECTORIZATION
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer) && !defined(NO_MANUAL_VECTORIZATION)
#define NO_MANUAL_VECTORIZATION
#endif
#endif
#include <hnswlib/hnswlib.h>

#include "base/cores.h"
#include "search/dot_product.h"

namespace kenning::search {
namespace {

// Squared L2 through kenning's kernels, which pick AVX-512 or AVX2 at run
// time. hnswlib's own L2Space picks its SIMD when compiled, and kenning is
// compiled for baseline x86-64, so it would run SSE. Distances are most of
// the build's and the search's time: at 50,000 × 1280 (M=12,
// ef_construction=48) this space builds 1.6× and searches 1.5× faster.
class KernelL2Space : public hnswlib::SpaceInterface<float> {
 public:
  explicit KernelL2Space(int dim) : dim_(dim) {}
  size_t get_data_size() override { return static_cast<size_t>(dim_) * sizeof(float); }
  hnswlib::DISTFUNC<float> get_dist_func() override { return &Distance; }
  void* get_dist_func_param() override { return &dim_; }

 private:
  static float Distance(const void* a, const void* b, const void* dim) {
    float out;
    SquaredDistances(static_cast<const float*>(a), 1, *static_cast<const int*>(dim),
                     static_cast<const float*>(b), &out);
    return out;
  }

  int dim_;
};

int Threads(int requested) { return requested > 0 ? requested : Cores(); }

// Runs fn(i) for i in [begin, n) on `threads` threads taking indices in turn.
template <typename Fn>
void ParallelEach(int begin, int n, int threads, Fn fn) {
  std::atomic<int> next{begin};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) fn(i);
    });
  }
  for (auto& th : pool) th.join();
}

}  // namespace

struct HnswIndex::Impl {
  explicit Impl(int dim) : space(dim) {}
  KernelL2Space space;
  std::unique_ptr<hnswlib::HierarchicalNSW<float>> graph;
};

HnswIndex::HnswIndex(std::unique_ptr<Impl> impl, int size, int dim, HnswOptions options)
    : impl_(std::move(impl)), size_(size), dim_(dim), options_(options) {}

HnswIndex::~HnswIndex() = default;

StatusOr<std::unique_ptr<HnswIndex>> HnswIndex::Build(const Matrix& base,
                                                      const HnswOptions& options) {
  if (base.rows() == 0 || base.cols() == 0) return InvalidArgumentError("HNSW base is empty");
  if (!base.allFinite()) return InvalidArgumentError("HNSW base holds NaN or infinite values");
  return Build(
      base.rows(), static_cast<int>(base.cols()),
      [&](int64_t i) { return base.row(static_cast<Eigen::Index>(i)).data(); }, options);
}

StatusOr<std::unique_ptr<HnswIndex>> HnswIndex::Build(
    int64_t rows, int dim, const std::function<const float*(int64_t)>& row,
    const HnswOptions& options) {
  if (rows <= 0 || dim <= 0) return InvalidArgumentError("HNSW base is empty");
  if (rows > std::numeric_limits<int>::max()) {
    return InvalidArgumentError("HNSW base has more rows than an int can count");
  }
  if (options.m < 2 || options.ef_construction < 1 || options.ef_search < 1) {
    return InvalidArgumentError("HNSW needs m >= 2, ef_construction >= 1 and ef_search >= 1");
  }
  const int n = static_cast<int>(rows);
  auto impl = std::make_unique<Impl>(dim);
  try {
    impl->graph = std::make_unique<hnswlib::HierarchicalNSW<float>>(
        &impl->space, n, options.m, options.ef_construction, options.seed);
    impl->graph->addPoint(row(0), 0);
    // hnswlib's addPoint is safe to call concurrently for distinct labels.
    auto cancelled = [&] {
      return options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed);
    };
    ParallelEach(1, n, Threads(options.threads), [&](int i) {
      if (!cancelled()) impl->graph->addPoint(row(i), static_cast<size_t>(i));
    });
    if (cancelled()) return UnavailableError("building the HNSW graph was cancelled");
    impl->graph->setEf(options.ef_search);
  } catch (const std::exception& e) {
    return ResourceExhaustedError(std::string("building the HNSW graph failed: ") + e.what());
  }
  return std::unique_ptr<HnswIndex>(new HnswIndex(std::move(impl), n, dim, options));
}

StatusOr<KnnResult> HnswIndex::Search(const Matrix& queries, int k, bool exclude_self) const {
  if (k < 1) return InvalidArgumentError("k must be at least 1, got " + std::to_string(k));
  if (queries.cols() != dim_) {
    return InvalidArgumentError("query dimension " + std::to_string(queries.cols()) +
                                " does not match the index dimension " + std::to_string(dim_));
  }
  if (!queries.allFinite()) return InvalidArgumentError("queries hold NaN or infinite values");
  if (exclude_self && queries.rows() != size_) {
    return InvalidArgumentError("exclude_self needs the queries to be the base itself");
  }
  const int m = static_cast<int>(queries.rows());
  const int fetch = std::min(size_, k + (exclude_self ? 1 : 0));
  KnnResult r;
  r.indices.setConstant(m, k, -1);
  r.squared_distances.setConstant(m, k, std::numeric_limits<float>::infinity());
  // searchKnn is const and thread-safe; ef is max(ef_search, fetch) via the
  // graph's own rule (it searches with max(ef_, k)).
  ParallelEach(0, m, Threads(options_.threads), [&](int q) {
    auto heap = impl_->graph->searchKnn(queries.row(q).data(), fetch);
    std::vector<std::pair<float, int>> found;
    while (!heap.empty()) {
      found.emplace_back(heap.top().first, static_cast<int>(heap.top().second));
      heap.pop();
    }
    std::sort(found.begin(), found.end());
    int out = 0;
    for (const auto& [d, i] : found) {
      if (exclude_self && i == q) continue;
      if (out == k) break;
      r.indices(q, out) = i;
      r.squared_distances(q, out) = d;
      ++out;
    }
  });
  return r;
}

Neighbours HnswIndex::SearchOne(const float* query, int k) const {
  auto heap = impl_->graph->searchKnn(query, static_cast<size_t>(std::min(k, size_)));
  Neighbours out;
  out.indices.resize(heap.size());
  out.squared_distances.resize(heap.size());
  // The heap pops the farthest first.
  for (size_t i = heap.size(); i-- > 0; heap.pop()) {
    out.indices[i] = static_cast<int>(heap.top().second);
    out.squared_distances[i] = heap.top().first;
  }
  return out;
}

}  // namespace kenning::search
