// In-process assessment of one 1280-d frame: CA-zero over the memory,
// CA-expert over every statement, and the decision, on the default and the
// paper method. 15 environments × 200 reference images (3,000), 100
// statements, 10,000 memory experiences; clustered random data shaped like
// embeddings. One thread (the service runs one assessment per request thread).
// The memory's labels are mixed (MemoryCompetent): in a third of the
// environments every other experience is not competent, so a frame's verdict
// there depends on which experience is nearest; the other environments' are
// all competent.
//
// BM_AssessDefault1M: the default method over 1,000,000 memory experiences
// (--large_memory=N for another size), searched through HNSW graphs with the
// service's MemoryIndexConfig. Isotropic Gaussian clusters in 1280-d are the
// worst case for any graph index (all distances concentrate); real embeddings
// lie near low-dimensional manifolds (HNSW recall@1 0.9993 on scene15,
// bench/knn_bench). So this case draws memory and frames from an
// 8-dimensional manifold per environment (plus small isotropic noise) with
// the same spread as the 10k case, builds the memory once (the build time is
// the build_s counter) and reports recall@1 of the memory search against an
// exact scan over 100 held-out frames (--large_queries=N for more). Measured
// on a 2 GHz EPYC (Zen 1, AVX2) with M=24, ef_construction=200, ef_search=64
// and --large_queries=1000: recall@1 0.998, median 1.46 ms, build 2221 s
// (64 sketch components, half-precision memory rows; README). At ef_construction=100 recall@1
// was 0.985 (1.71 ms, build 1007 s on Zen 5). A query's misses do not depend
// on ef_search (200,000 experiences at ef_construction=100: the same misses
// at ef 64, 128 and 512) but on the build: 200,000 experiences, 2,000
// frames: ef_construction 100 0.979, M=32 0.971, ef_construction 200 1.000
// (built in 126, 117 and 213 s). Filter the case out for quick runs
// (--benchmark_filter='Default$|Paper').
//
//   build/bench/assess_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
//   bench/run runs the 10k cases (not the 1M one) next to bench/assess_numpy.py;
//   --dump=DIR writes their inputs and answers for its --check (see Dump).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "bench/clustered_environments.h"
#include "reasoning/ca_expert.h"
#include "reasoning/ca_zero.h"
#include "reasoning/decision.h"
#include "reasoning/memory.h"
#include "reasoning/visual_space.h"
#include "references/npy_reader.h"

namespace kenning {
namespace {

constexpr int kDim = 1280, kEnvironments = 15, kPerEnvironment = 200, kWords = 100;

struct Fixture {
  reasoning::MethodConfig method;
  reasoning::VisualSpace space;
  reasoning::Memory memory;
  reasoning::ExpertModel expert;
  reasoning::SpaceCalibration calibration;
  std::vector<search::Vector> frames;
  // The raw inputs, one row each, for --dump (empty in the 1M case).
  search::Matrix references, memory_raw, env_words, concepts;
};

using bench::Around;

// Experience i lies in environment i % kEnvironments. In the environments
// e % 3 == 0 every other experience is not competent; the others are competent.
bool MemoryCompetent(int i) { return (i % kEnvironments) % 3 != 0 || (i / kEnvironments) % 2 != 0; }
// Every other statement says competent.
bool StatementCompetent(int s) { return s % 2 == 0; }

Fixture Build(const reasoning::MethodConfig& method, int memory_size, int statements) {
  std::mt19937 rng(7);
  std::normal_distribution<float> normal;
  std::vector<search::Vector> centres;
  std::vector<reasoning::EnvironmentImages> envs = bench::ClusteredEnvironments(
      kEnvironments, kPerEnvironment, kDim, 0.5f, rng, normal, &centres);
  Fixture f;
  f.method = method;
  f.calibration = *reasoning::CalibrateSpace(envs, method);
  f.space =
      *reasoning::VisualSpace::Build(envs, method, f.calibration.scale, f.calibration.kernel_width);
  std::vector<reasoning::Experience> items;
  for (int i = 0; i < memory_size; ++i) {
    items.push_back({i, MemoryCompetent(i), reasoning::ExperienceSource::kHuman,
                     Around(centres[static_cast<size_t>(i % kEnvironments)], rng, 0.5f)});
  }
  f.memory = *reasoning::Memory::Build(f.space, items);
  f.references.resize(kEnvironments * kPerEnvironment, kDim);
  for (int e = 0; e < kEnvironments; ++e) {
    f.references.middleRows(e * kPerEnvironment, kPerEnvironment) =
        envs[static_cast<size_t>(e)].embeddings;
  }
  f.memory_raw.resize(memory_size, kDim);
  for (int i = 0; i < memory_size; ++i)
    f.memory_raw.row(i) = items[static_cast<size_t>(i)].raw.transpose();
  search::Matrix words(kEnvironments, kWords);
  for (int e = 0; e < kEnvironments; ++e) {
    for (int j = 0; j < kWords; ++j) words(e, j) = normal(rng);
  }
  std::vector<reasoning::ExpertStatement> list;
  for (int s = 0; s < statements; ++s) {
    reasoning::ExpertStatement st;
    st.id = s;
    st.competent = StatementCompetent(s);
    st.text = "statement " + std::to_string(s);
    st.concept_vector = search::Vector(kWords);
    for (int j = 0; j < kWords; ++j) st.concept_vector[j] = normal(rng);
    list.push_back(std::move(st));
  }
  f.env_words = words;
  f.concepts.resize(statements, kWords);
  for (int s = 0; s < statements; ++s)
    f.concepts.row(s) = list[static_cast<size_t>(s)].concept_vector.transpose();
  f.expert = *reasoning::ExpertModel::Build(words, f.space.names(), std::move(list), method);
  for (int i = 0; i < 64; ++i) {
    f.frames.push_back(Around(centres[static_cast<size_t>(i % kEnvironments)], rng, 0.5f));
  }
  return f;
}

// The whole per-frame path: features, both distributions, CA-zero, CA-expert, the decision.
reasoning::Decision AssessOne(const Fixture& f, const search::Vector& frame,
                              double* p_known = nullptr) {
  search::Vector g = f.space.Features(frame);
  reasoning::VisualSpace::Distributions dist = f.space.Distribute(g, true);
  reasoning::CaZeroResult zero = reasoning::AssessCaZero(
      f.memory, g, dist.neighbourhood, f.calibration.kernel_width, f.method, dist.reference_d2);
  reasoning::ExpertResult expert = f.expert.Assess(dist.relatedness);
  if (p_known != nullptr) *p_known = zero.p_known;
  return reasoning::Decide(zero, expert);
}

// Assesses the fixture's frames in turn, one per iteration. The p50_us
// counter is the median of the iterations' own times (a loaded machine's
// stalls move the mean, not the median; bench/assess_numpy.py reports the same).
void AssessFrames(benchmark::State& state, const Fixture& f) {
  size_t i = 0;
  std::vector<double> micros;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    reasoning::Decision d = AssessOne(f, f.frames[i++ % f.frames.size()]);
    benchmark::DoNotOptimize(d);
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
  }
  if (micros.empty()) return;
  std::nth_element(micros.begin(), micros.begin() + micros.size() / 2, micros.end());
  state.counters["p50_us"] = micros[micros.size() / 2];
}

void Assess(benchmark::State& state, const reasoning::MethodConfig& method,
            const std::string& key) {
  static std::map<std::string, Fixture> cache;
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, Build(method, 10000, 100)).first;
  AssessFrames(state, it->second);
}

// Manifold data: centre + B_e z (z ∈ R^8) + small noise.
struct Manifolds {
  std::vector<search::Vector> centres;
  std::vector<search::Matrix> bases;  // 1280 × 8 each, stored as rows of d
  search::Vector Sample(int e, std::mt19937& rng) const {
    std::normal_distribution<float> normal;
    search::Vector z(8);
    for (int j = 0; j < 8; ++j) z[j] = normal(rng);
    search::Vector v = centres[static_cast<size_t>(e)] + bases[static_cast<size_t>(e)] * z;
    for (int j = 0; j < v.size(); ++j) v[j] += 0.05f * normal(rng);
    return v;
  }
};

struct LargeFixture {
  Fixture base;
  Manifolds manifolds;
  double build_seconds = 0, recall = 0;
};

// --large_memory=N: the large case's memory size (1,000,000 unless given;
// above MemoryIndexConfig::approximate_above for the graphs to be used).
size_t large_memory = 1'000'000;
// --large_queries=N: held-out frames for its recall@1 (100 unless given).
int large_queries = 100;

const LargeFixture& Large() {
  static LargeFixture* f = [] {
    auto* out = new LargeFixture;
    out->base = Build(reasoning::DefaultMethod(), 0, 100);
    std::mt19937 rng(11);
    std::normal_distribution<float> normal;
    const float spread = 0.5f / std::sqrt(8.0f);
    for (int e = 0; e < kEnvironments; ++e) {
      search::Vector c(kDim);
      for (int j = 0; j < kDim; ++j) c[j] = std::abs(normal(rng));
      search::Matrix b(kDim, 8);
      for (int i = 0; i < kDim; ++i) {
        for (int j = 0; j < 8; ++j) b(i, j) = spread * normal(rng);
      }
      out->manifolds.centres.push_back(c);
      out->manifolds.bases.push_back(b);
    }
    const size_t n = large_memory;
    auto start = std::chrono::steady_clock::now();
    reasoning::Memory memory = *reasoning::Memory::Build(out->base.space, n, [&](size_t i) {
      return reasoning::Experience{static_cast<int64_t>(i), i % 3 != 0,
                                   reasoning::ExperienceSource::kImported,
                                   out->manifolds.Sample(static_cast<int>(i % kEnvironments), rng)};
    });
    out->base.memory = *memory.Indexed(out->base.space);
    out->build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out->base.frames.clear();
    for (int i = 0; i < large_queries; ++i) {
      out->base.frames.push_back(out->manifolds.Sample(i % kEnvironments, rng));
    }
    int hits = 0;
    std::vector<reasoning::Memory::Match> found, exact;
    for (const search::Vector& frame : out->base.frames) {
      search::Vector g = out->base.space.Features(frame);
      out->base.memory.Nearest(g, 1, &found);
      out->base.memory.NearestExact(g, 1, &exact);
      hits += found[0].index == exact[0].index;
    }
    out->recall = hits / static_cast<double>(out->base.frames.size());
    std::fprintf(stderr, "%zu-experience memory: built in %.1f s, approximate %d, recall@1 %.3f\n",
                 n, out->build_seconds, out->base.memory.approximate() ? 1 : 0, out->recall);
    return out;
  }();
  return *f;
}

void BM_AssessDefault1M(benchmark::State& state) {
  const LargeFixture& large = Large();
  AssessFrames(state, large.base);
  state.counters["recall@1"] = large.recall;
  state.counters["build_s"] = large.build_seconds;
}

// The default's rule, CA-zero without its calibration (default/calibrated=0/
// weight=1): what bench/assess_numpy.py computes and --dump checks.
reasoning::MethodConfig DefaultRule() {
  reasoning::MethodConfig m = reasoning::DefaultMethod();
  m.known_calibration.enabled = false;
  m.continue_weight = 1;
  return m;
}

void BM_AssessDefault(benchmark::State& state) {
  Assess(state, reasoning::DefaultMethod(), "default");
}
void BM_AssessRule(benchmark::State& state) { Assess(state, DefaultRule(), "rule"); }
void BM_AssessPaper(benchmark::State& state) { Assess(state, reasoning::PaperMethod(), "paper"); }
// The default method with every reference distance exact (no principal-
// component sketch, ReferenceScanConfig::components 0), for comparison.
void BM_AssessDefaultExact(benchmark::State& state) {
  reasoning::MethodConfig method = reasoning::DefaultMethod();
  method.reference_scan.components = 0;
  Assess(state, method, "default-exact");
}
BENCHMARK(BM_AssessDefault)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssessRule)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssessDefaultExact)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssessPaper)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssessDefault1M)->Unit(benchmark::kMicrosecond);

// --dump=DIR: the 10k fixture's raw inputs as float32 .npy files
// (references, memory, env_words, concepts, frames, and the labels
// memory_competent and statement_competent as 0/1 columns) and, per method
// (the default's rule, DefaultRule, under the name "default"),
// its calibration (space_<method>.npy: the features' scale, S* and the share
// width, the numbers the service also computes once) and each frame's verdict
// (1 competent, −1 incompetent, 0 unknown) and P(known) as
// answers_<method>.npy (64 × 2), so that bench/assess_numpy.py --check DIR
// can show it computes the same assessment.
int Dump(const std::string& dir) {
  for (const reasoning::MethodConfig& method : {DefaultRule(), reasoning::PaperMethod()}) {
    Fixture f = Build(method, 10000, 100);
    search::Matrix frames(static_cast<Eigen::Index>(f.frames.size()), kDim);
    search::Matrix answers(frames.rows(), 2);
    for (Eigen::Index i = 0; i < frames.rows(); ++i) {
      frames.row(i) = f.frames[static_cast<size_t>(i)].transpose();
      double p_known = 0;
      reasoning::Verdict v = AssessOne(f, f.frames[static_cast<size_t>(i)], &p_known).verdict;
      answers(i, 0) = v == reasoning::Verdict::kCompetent     ? 1.0f
                      : v == reasoning::Verdict::kIncompetent ? -1.0f
                                                              : 0.0f;
      answers(i, 1) = static_cast<float>(p_known);
    }
    search::Matrix space(1, 3);
    space << static_cast<float>(f.calibration.scale),
        static_cast<float>(f.calibration.kernel_width), static_cast<float>(f.space.share_width());
    search::Matrix memory_competent(f.memory_raw.rows(), 1),
        statement_competent(f.concepts.rows(), 1);
    for (Eigen::Index i = 0; i < memory_competent.rows(); ++i)
      memory_competent(i, 0) = MemoryCompetent(static_cast<int>(i)) ? 1.0f : 0.0f;
    for (Eigen::Index s = 0; s < statement_competent.rows(); ++s)
      statement_competent(s, 0) = StatementCompetent(static_cast<int>(s)) ? 1.0f : 0.0f;
    const std::vector<std::pair<std::string, const search::Matrix*>> files = {
        {"references", &f.references},
        {"memory", &f.memory_raw},
        {"env_words", &f.env_words},
        {"concepts", &f.concepts},
        {"frames", &frames},
        {"answers_" + method.name, &answers},
        {"space_" + method.name, &space},
        {"memory_competent", &memory_competent},
        {"statement_competent", &statement_competent}};
    for (const auto& [name, m] : files) {
      Status s = references::WriteNpyFloat32(*m, dir + "/" + name + ".npy");
      if (!s.ok()) {
        std::fprintf(stderr, "%s\n", s.ToString().c_str());
        return 1;
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace kenning

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg(argv[i]);
    if (arg.rfind("--dump=", 0) == 0) return kenning::Dump(argv[i] + 7);
    const bool memory = arg.rfind("--large_memory=", 0) == 0;
    const bool queries = arg.rfind("--large_queries=", 0) == 0;
    if (memory || queries) {
      if (memory) kenning::large_memory = std::stoul(arg.substr(15));
      if (queries) kenning::large_queries = std::stoi(arg.substr(16));
      // Taken out before the benchmark library reads the rest.
      std::copy(argv + i + 1, argv + argc + 1, argv + i);
      --argc;
      --i;
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
