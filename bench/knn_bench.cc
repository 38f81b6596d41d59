// Exact kNN, calibration and HNSW on 3,000 and 30,000 × 1280 float vectors.
//
//   build/bench/knn_bench                       Google Benchmark tables
//   build/bench/knn_bench --self_knn=X.npy --out=I.npy [--k=1] [--repeat=3]
//       one timed self-kNN (self excluded) of an (n, d) float32 .npy, writing
//       the neighbour indices as an (n, k) int32 .npy: bench/knn_vs_faiss.py
//       compares these with faiss IndexFlatL2 on the same vectors.
//   build/bench/knn_bench --calibrate=FILE.knref [--repeat=3]
//       the work of `kenning calibrate FILE`, timed inside this process: read
//       the reference file and solve S* (search::Calibrate), --repeat times;
//       prints JSON (S*, images, each repetition's seconds in all and reading) for
//       bench/calibrate_vs_faiss.py, which times faiss + numpy on the same work.
//
// BLAS: the exact products use OpenBLAS (libopenblas0-pthread) when the
// embeddings library found it at configure time (CMake cache variable
// KENNING_OPENBLAS), else Eigen's own GEMM.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "references/npy_reader.h"
#include "references/reference_set.h"
#include "search/calibration.h"
#include "search/hnsw_index.h"
#include "search/knn.h"

namespace kenning {
namespace {

// Clustered Gaussian data (like embeddings: structure, not uniform noise).
const search::Matrix& Data(int rows) {
  static std::map<int, search::Matrix> cache;
  auto it = cache.find(rows);
  if (it != cache.end()) return it->second;
  std::mt19937 rng(rows);
  std::normal_distribution<float> normal;
  const int dim = 1280, clusters = 50;
  search::Matrix centres(clusters, dim);
  for (int i = 0; i < centres.size(); ++i) centres.data()[i] = normal(rng);
  search::Matrix x(rows, dim);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < dim; ++c) x(r, c) = centres(r % clusters, c) + 0.5f * normal(rng);
  }
  return cache.emplace(rows, std::move(x)).first->second;
}

void BM_ExactSelfKnn(benchmark::State& state) {
  const search::Matrix& x = Data(static_cast<int>(state.range(0)));
  search::ExactKnnIndex index = *search::ExactKnnIndex::Create(x);
  for (auto _ : state) benchmark::DoNotOptimize(index.SearchSelf(1));
  state.SetItemsProcessed(state.iterations() * x.rows());
}
BENCHMARK(BM_ExactSelfKnn)->Arg(3000)->Arg(30000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Calibrate(benchmark::State& state) {
  const search::Matrix& x = Data(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(search::Calibrate(x, {}));
}
BENCHMARK(BM_Calibrate)->Arg(3000)->Arg(30000)->Unit(benchmark::kMillisecond)->UseRealTime();

// One frame against 13,000 vectors (10k memories + 3k references): the
// per-frame floor of an exact scan.
void BM_SingleQuery(benchmark::State& state) {
  const search::Matrix& x = Data(13000);
  search::ExactKnnIndex index = *search::ExactKnnIndex::Create(x);
  search::Vector q = Data(3000).row(7).transpose();
  for (auto _ : state) benchmark::DoNotOptimize(index.SearchOne(q, 1));
}
BENCHMARK(BM_SingleQuery)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_HnswSelfKnn(benchmark::State& state) {
  const search::Matrix& x = Data(static_cast<int>(state.range(0)));
  auto hnsw = search::HnswIndex::Build(x);
  search::KnnResult exact = *search::ExactKnnIndex::Create(x)->SearchSelf(1);
  search::KnnResult approx;
  for (auto _ : state) approx = *(*hnsw)->Search(x, 1, true);
  int hits = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) hits += approx.indices(i, 0) == exact.indices(i, 0);
  state.counters["recall@1"] = static_cast<double>(hits) / static_cast<double>(x.rows());
  state.SetItemsProcessed(state.iterations() * x.rows());
}
BENCHMARK(BM_HnswSelfKnn)->Arg(3000)->Arg(30000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_HnswBuild(benchmark::State& state) {
  const search::Matrix& x = Data(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(search::HnswIndex::Build(x));
}
BENCHMARK(BM_HnswBuild)->Arg(3000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// Real embeddings, when `kenning references build` has written them to
// var/references/: HNSW recall@1 of scene15 test queries against the train
// references (MobileNetV2), against the exact answer.
void BM_HnswScene15(benchmark::State& state) {
  const std::string dir = std::string(KENNING_SOURCE_DIR) + "/var/references/";
  StatusOr<references::ReferenceSet> train =
      references::LoadReferenceSet(dir + "scene15_train_mobilenetv2.knref");
  StatusOr<references::ReferenceSet> test =
      references::LoadReferenceSet(dir + "scene15_test_mobilenetv2.knref");
  if (!train.ok() || !test.ok()) {
    state.SkipWithError("build var/references/scene15_{train,test}_mobilenetv2.knref first");
    return;
  }
  search::Matrix base = train->Stacked(), queries = test->Stacked();
  auto hnsw = search::HnswIndex::Build(base);
  search::KnnOptions options;
  search::KnnResult exact = *search::ExactKnnIndex::Create(base)->Search(queries, options);
  search::KnnResult approx;
  for (auto _ : state) approx = *(*hnsw)->Search(queries, 1);
  int hits = 0;
  for (Eigen::Index i = 0; i < queries.rows(); ++i)
    hits += approx.indices(i, 0) == exact.indices(i, 0);
  state.counters["recall@1"] = static_cast<double>(hits) / static_cast<double>(queries.rows());
  state.SetItemsProcessed(state.iterations() * queries.rows());
}
BENCHMARK(BM_HnswScene15)->Unit(benchmark::kMillisecond)->UseRealTime();

// (n, k) int32 .npy.
void WriteIndices(const search::IndexMatrix& idx, const std::string& path) {
  std::string header = "{'descr': '<i4', 'fortran_order': False, 'shape': (" +
                       std::to_string(idx.rows()) + ", " + std::to_string(idx.cols()) + "), }";
  header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const char len[2] = {static_cast<char>(header.size() & 0xFF),
                       static_cast<char>(header.size() >> 8)};
  out.write(len, 2);
  out << header;
  out.write(reinterpret_cast<const char*>(idx.data()),
            static_cast<std::streamsize>(idx.size() * sizeof(int)));
}

std::string Flag(int argc, char** argv, const char* name, const char* fallback) {
  const std::string prefix = std::string("--") + name + "=";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], prefix.c_str(), prefix.size()) == 0) return argv[i] + prefix.size();
  }
  return fallback;
}

int RunSelfKnn(int argc, char** argv) {
  StatusOr<search::Matrix> x = references::ReadNpyFloat32(Flag(argc, argv, "self_knn", ""));
  if (!x.ok()) {
    std::fprintf(stderr, "%s\n", x.status().ToString().c_str());
    return 1;
  }
  const int k = std::stoi(Flag(argc, argv, "k", "1"));
  const int repeat = std::stoi(Flag(argc, argv, "repeat", "3"));
  search::ExactKnnIndex index = *search::ExactKnnIndex::Create(*x);
  search::KnnResult r;
  double best = 1e30;
  for (int i = 0; i < repeat; ++i) {
    auto start = std::chrono::steady_clock::now();
    r = *index.SearchSelf(k);
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  WriteIndices(r.indices, Flag(argc, argv, "out", "indices.npy"));
  std::printf("kenning exact self-kNN %lld x %lld, k=%d: best of %d %.4f s\n",
              static_cast<long long>(x->rows()), static_cast<long long>(x->cols()), k, repeat,
              best);
  return 0;
}

int RunCalibrate(int argc, char** argv) {
  const std::string file = Flag(argc, argv, "calibrate", "");
  const int repeat = std::stoi(Flag(argc, argv, "repeat", "3"));
  std::string seconds, read_seconds;
  search::CalibrationReport report;
  for (int i = 0; i < repeat; ++i) {
    auto start = std::chrono::steady_clock::now();
    StatusOr<references::ReferenceSet> set = references::LoadReferenceSet(file);
    if (!set.ok()) {
      std::fprintf(stderr, "%s\n", set.status().ToString().c_str());
      return 1;
    }
    const double read =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    search::CalibrationOptions options;
    options.embedder_name = set->embedder_name;
    options.embedder_version = set->embedder_version;
    options.dataset = set->dataset;
    StatusOr<search::CalibrationReport> r = search::Calibrate(set->Stacked(), options);
    if (!r.ok()) {
      std::fprintf(stderr, "%s\n", r.status().ToString().c_str());
      return 1;
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    seconds += (i > 0 ? ", " : "") + std::to_string(s);
    read_seconds += (i > 0 ? ", " : "") + std::to_string(read);
    report = *r;
  }
  std::printf("{\"s_star\": %.17g, \"images\": %lld, \"seconds\": [%s], \"read_seconds\": [%s]}\n",
              report.s_star, static_cast<long long>(report.n), seconds.c_str(),
              read_seconds.c_str());
  return 0;
}

}  // namespace
}  // namespace kenning

int main(int argc, char** argv) {
  if (!kenning::Flag(argc, argv, "self_knn", "").empty()) return kenning::RunSelfKnn(argc, argv);
  if (!kenning::Flag(argc, argv, "calibrate", "").empty()) return kenning::RunCalibrate(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
