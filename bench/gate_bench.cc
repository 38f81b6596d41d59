// The cost of the assessment gate (base/fifo_gate.h) per pass: 16 threads,
// as many as bench/http_bench.sh's connections, each passing the gate with
// 3 slots (kenning serve's default on 2 cores) around a few microseconds of
// work, against the same work without the gate. Items per second = passes.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>

#include "base/fifo_gate.h"

namespace {

// About 5 µs of arithmetic the compiler cannot drop.
double Work(double seed) {
  double x = seed;
  for (int i = 0; i < 2000; ++i) x = std::sqrt(x + 1.0);
  return x;
}

kenning::FifoGate gate(3);

void BM_ThroughTheGate(benchmark::State& state) {
  double sink = 0;
  for (auto _ : state) {
    kenning::FifoGate::Pass pass(gate);
    sink += Work(sink);
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ThroughTheGate)->Threads(16)->UseRealTime();

void BM_WithoutTheGate(benchmark::State& state) {
  double sink = 0;
  for (auto _ : state) sink += Work(sink);
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WithoutTheGate)->Threads(16)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
