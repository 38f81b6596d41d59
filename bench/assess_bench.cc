// In-process assessment of one 1280-d frame: CA-zero over the memory,
// CA-expert over every statement, and the decision, on the default and the
// paper method. 15 environments × 200 reference images (3,000), 100
// statements, 10,000 memory experiences; clustered random data shaped like
// embeddings. One thread (the service runs one assessment per request thread).
//
//   build/bench/assess_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only

#include <benchmark/benchmark.h>

#include <map>
#include <random>
#include <string>
#include <vector>

#include "reasoning/ca_expert.h"
#include "reasoning/ca_zero.h"
#include "reasoning/decision.h"
#include "reasoning/memory.h"
#include "reasoning/visual_space.h"

namespace kenning {
namespace {

constexpr int kDim = 1280, kEnvironments = 15, kPerEnvironment = 200, kWords = 100;

struct Fixture {
  MethodConfig method;
  VisualSpace space;
  Memory memory;
  ExpertModel expert;
  SpaceCalibration calibration;
  std::vector<Vector> frames;
};

Vector Around(const Vector& centre, std::mt19937& rng, float spread) {
  std::normal_distribution<float> noise(0, spread);
  Vector v = centre;
  for (int j = 0; j < v.size(); ++j) v[j] += noise(rng);
  return v;
}

Fixture Build(const MethodConfig& method, int memory_size, int statements) {
  std::mt19937 rng(7);
  std::normal_distribution<float> normal;
  std::vector<Vector> centres;
  std::vector<EnvironmentImages> envs;
  for (int e = 0; e < kEnvironments; ++e) {
    Vector c(kDim);
    for (int j = 0; j < kDim; ++j) c[j] = std::abs(normal(rng));
    centres.push_back(c);
    EnvironmentImages env;
    env.name = "env" + std::to_string(e);
    env.embeddings.resize(kPerEnvironment, kDim);
    for (int i = 0; i < kPerEnvironment; ++i) env.embeddings.row(i) = Around(c, rng, 0.5f);
    envs.push_back(std::move(env));
  }
  Fixture f;
  f.method = method;
  f.calibration = *CalibrateSpace(envs, method);
  f.space = *VisualSpace::Build(envs, method, f.calibration.scale, f.calibration.kernel_width);
  std::vector<Experience> items;
  for (int i = 0; i < memory_size; ++i) {
    items.push_back({i, i % 3 != 0, ExperienceSource::kHuman,
                     Around(centres[static_cast<size_t>(i % kEnvironments)], rng, 0.5f)});
  }
  f.memory = *Memory::Build(f.space, items);
  Matrix words(kEnvironments, kWords);
  for (int e = 0; e < kEnvironments; ++e) {
    for (int j = 0; j < kWords; ++j) words(e, j) = normal(rng);
  }
  std::vector<ExpertStatement> list;
  for (int s = 0; s < statements; ++s) {
    ExpertStatement st;
    st.id = s;
    st.competent = s % 2 == 0;
    st.text = "statement " + std::to_string(s);
    st.concept_vector = Vector(kWords);
    for (int j = 0; j < kWords; ++j) st.concept_vector[j] = normal(rng);
    list.push_back(std::move(st));
  }
  f.expert = *ExpertModel::Build(words, f.space.names(), std::move(list), method);
  for (int i = 0; i < 64; ++i) {
    f.frames.push_back(Around(centres[static_cast<size_t>(i % kEnvironments)], rng, 0.5f));
  }
  return f;
}

void Assess(benchmark::State& state, const MethodConfig& method) {
  static std::map<std::string, Fixture> cache;
  auto it = cache.find(method.name);
  if (it == cache.end()) it = cache.emplace(method.name, Build(method, 10000, 100)).first;
  const Fixture& f = it->second;
  size_t i = 0;
  for (auto _ : state) {
    Vector g = f.space.Features(f.frames[i++ % f.frames.size()]);
    VisualSpace::Distributions dist = f.space.Distribute(g, true);
    CaZeroResult zero =
        AssessCaZero(f.memory, g, dist.neighbourhood, f.calibration.kernel_width, method);
    ExpertResult expert = f.expert.Assess(dist.relatedness);
    Decision d = Decide(zero, expert);
    benchmark::DoNotOptimize(d);
  }
}

void BM_AssessDefault(benchmark::State& state) { Assess(state, DefaultMethod()); }
void BM_AssessPaper(benchmark::State& state) { Assess(state, PaperMethod()); }
BENCHMARK(BM_AssessDefault)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssessPaper)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kenning

BENCHMARK_MAIN();
