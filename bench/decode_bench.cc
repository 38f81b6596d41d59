// The robot's per-frame body: 1280 numbers as "%.4f" (bench/wrk/assess.lua's
// frame), split by the server's fast path and, for comparison, parsed whole
// by nlohmann::json.
#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <random>
#include <string>

#include "server/embedding_json.h"

namespace {

std::string Body(int dim) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::string body = R"({"robot":"wrk-robot","session":"bench","embedding":[)";
  char number[16];
  for (int i = 0; i < dim; ++i) {
    std::snprintf(number, sizeof number, "%.4f", uniform(rng));
    if (i > 0) body += ',';
    body += number;
  }
  return body + "]}";
}

void BM_SplitEmbedding(benchmark::State& state) {
  const std::string body = Body(1280);
  for (auto _ : state) {
    auto split = kenning::server::SplitEmbedding(body, 65536);
    if (!split) state.SkipWithError("the fast path refused the body");
    benchmark::DoNotOptimize(split);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * body.size()));
}
BENCHMARK(BM_SplitEmbedding);

void BM_ParseWholeBody(benchmark::State& state) {
  const std::string body = Body(1280);
  for (auto _ : state) {
    auto j = nlohmann::json::parse(body);
    benchmark::DoNotOptimize(j);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * body.size()));
}
BENCHMARK(BM_ParseWholeBody);

}  // namespace

BENCHMARK_MAIN();
