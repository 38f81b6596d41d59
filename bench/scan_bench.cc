// Concurrent reference scans: every request thread of the server scans the
// whole reference set (2,985 × 1280 floats for scene15 train) once per frame.
// Side by side, with the same threads and queries: each thread scanning
// alone (DotProducts), and the scans coalesced into shared passes
// (BatchedScan). items_per_second is scans per second over all threads.
// The service keeps the references as halves (VisualSpace): every benchmark
// runs on float rows and on half rows of the same values.
//
//   build/bench/scan_bench [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "search/batched_scan.h"
#include "search/dot_product.h"
#include "search/half.h"

namespace kenning {
namespace {

constexpr int kRows = 2985, kCols = 1280;

template <typename T>
const std::vector<T>& References();

template <>
const std::vector<float>& References() {
  static const std::vector<float> a = [] {
    std::mt19937 rng(11);
    std::normal_distribution<float> normal;
    std::vector<float> v(static_cast<size_t>(kRows) * kCols);
    for (auto& x : v) x = normal(rng);
    return v;
  }();
  return a;
}

template <>
const std::vector<search::Half>& References() {
  static const std::vector<search::Half> a = [] {
    const std::vector<float>& f = References<float>();
    std::vector<search::Half> v(f.size());
    search::ToHalf(f.data(), static_cast<int64_t>(f.size()), v.data());
    return v;
  }();
  return a;
}

std::vector<float> Query(int seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  std::vector<float> x(kCols);
  for (auto& v : x) v = normal(rng);
  return x;
}

search::BatchedScan& Shared() {
  static search::BatchedScan scan;
  return scan;
}

// Each thread scans with its own query: alone, or through one shared BatchedScan.
template <bool kBatched, typename T>
void BM_Scan(benchmark::State& state) {
  const std::vector<T>& a = References<T>();
  const std::vector<float> x = Query(state.thread_index());
  std::vector<float> out(kRows);
  const search::BatchedScan::Counts before = Shared().counts();  // no scan runs before the loop
  for (auto _ : state) {
    if (kBatched) {
      Shared().DotProducts(a.data(), kRows, kCols, x.data(), out.data());
    } else {
      search::DotProducts(a.data(), kRows, kCols, x.data(), out.data());
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  if (kBatched && state.thread_index() == 0) {
    const search::BatchedScan::Counts c = Shared().counts();
    const double passes = double(c.passes - before.passes);
    state.counters["scans_per_pass"] = passes > 0 ? double(c.scans - before.scans) / passes : 0.0;
  }
}

// One thread computing `range(0)` queries in one pass: the pass's cost
// against its size.
template <typename T>
void BM_ScanMany(benchmark::State& state) {
  const std::vector<T>& a = References<T>();
  const int count = static_cast<int>(state.range(0));
  std::vector<std::vector<float>> x, out;
  std::vector<const float*> xs;
  std::vector<float*> outs;
  for (int q = 0; q < count; ++q) {
    x.push_back(Query(q));
    out.emplace_back(kRows);
  }
  for (int q = 0; q < count; ++q) {
    xs.push_back(x[q].data());
    outs.push_back(out[q].data());
  }
  for (auto _ : state) {
    search::DotProductsMany(a.data(), kRows, kCols, xs.data(), count, outs.data());
    benchmark::DoNotOptimize(outs.data());
  }
  state.SetItemsProcessed(state.iterations() * count);
}

BENCHMARK_TEMPLATE(BM_Scan, false, float)
    ->ThreadRange(1, 16)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Scan, true, float)
    ->ThreadRange(1, 16)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Scan, true, search::Half)
    ->ThreadRange(1, 16)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_ScanMany, float)
    ->DenseRange(1, 4)
    ->Arg(6)
    ->Arg(8)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_ScanMany, search::Half)
    ->DenseRange(1, 4)
    ->Arg(6)
    ->Arg(8)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kenning

BENCHMARK_MAIN();
