// Word-vector benchmarks on a real .kvec file: open + first lookup (the mmap
// path), lookups, exact nearest-neighbour scans and phrase embedding.
//
//   KENNING_BENCH_VECTORS=/path/file.kvec build/bench/vectors_bench
// (default: var/vectors/wink-100d.kvec). bench/vectors_vs_gensim.py runs
// this next to gensim and prints the comparison.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "wordvec/phrase_embedder.h"
#include "wordvec/word_vectors.h"

namespace kenning {
namespace {

std::string VectorsPath() {
  const char* env = std::getenv("KENNING_BENCH_VECTORS");
  return env != nullptr ? env : std::string(KENNING_SOURCE_DIR) + "/var/vectors/wink-100d.kvec";
}

// The opened file, or nullptr (the benchmark then reports the error).
const wordvec::WordVectors* Vectors(benchmark::State& state) {
  static StatusOr<wordvec::WordVectors>* vectors =
      new StatusOr<wordvec::WordVectors>(wordvec::WordVectors::Open(VectorsPath()));
  if (!vectors->ok()) {
    state.SkipWithError(vectors->status().ToString().c_str());
    return nullptr;
  }
  return &vectors->value();
}

// A word in the middle of the vocabulary (or "forest" when present).
std::string ProbeWord(const wordvec::WordVectors& v) {
  if (v.FindExact("forest")) return "forest";
  return std::string(v.word(v.size() / 2));
}

void BM_OpenAndFirstLookup(benchmark::State& state) {
  const wordvec::WordVectors* warm = Vectors(state);
  if (warm == nullptr) return;
  const std::string word = ProbeWord(*warm);
  const std::string path = VectorsPath();
  for (auto _ : state) {
    StatusOr<wordvec::WordVectors> v = wordvec::WordVectors::Open(path);
    StatusOr<size_t> index = v->Find(word);
    float first = v->vector(*index)[0];
    benchmark::DoNotOptimize(first);
  }
}
BENCHMARK(BM_OpenAndFirstLookup)->Unit(benchmark::kMicrosecond);

void BM_Find(benchmark::State& state) {
  const wordvec::WordVectors* v = Vectors(state);
  if (v == nullptr) return;
  std::vector<std::string> words;
  for (size_t i = 0; i < v->size(); i += v->size() / 1000 + 1) words.emplace_back(v->word(i));
  size_t found = 0;
  for (auto _ : state) {
    for (const auto& w : words) found += v->FindExact(w).has_value();
  }
  benchmark::DoNotOptimize(found);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * words.size()));
}
BENCHMARK(BM_Find);

void BM_Nearest(benchmark::State& state) {
  const wordvec::WordVectors* v = Vectors(state);
  if (v == nullptr) return;
  search::Vector query = v->vector(*v->Find(ProbeWord(*v)));
  for (auto _ : state) {
    StatusOr<std::vector<wordvec::Neighbor>> n = v->Nearest(query, 10);
    benchmark::DoNotOptimize(n);
  }
  state.counters["words"] = static_cast<double>(v->size());
  state.counters["dim"] = static_cast<double>(v->dim());
}
BENCHMARK(BM_Nearest)->Unit(benchmark::kMillisecond);

void BM_EmbedPhrase(benchmark::State& state) {
  const wordvec::WordVectors* v = Vectors(state);
  if (v == nullptr) return;
  wordvec::PhraseEmbedder embedder(*v);
  const std::string phrase = v->FindExact("living") ? "livingroom" : ProbeWord(*v);
  for (auto _ : state) {
    StatusOr<wordvec::PhraseEmbedding> p = embedder.Embed(phrase);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_EmbedPhrase)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kenning

BENCHMARK_MAIN();
