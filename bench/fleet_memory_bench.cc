// What a fleet's waits leave in the memory: memory rows and the cost of an
// assessment after many prompts answered late, with the default method as
// shipped (MethodConfig::merge_fraction 0.1) and with every joined frame
// stored (merge=0), side by side in one run, through a real
// CompetenceService over a SQLite store in a temporary folder.
//
// The data are shaped like bench/assess_bench's: 15 environments × 200
// reference images, clustered 1280-d vectors. Each visit is one view of an
// environment (a point of its cluster); the robot's frames are that view plus
// sensor noise (0.02 of the cluster's spread per dimension) — a robot that
// stands and waits. A visit: the first frame asks, the robot keeps sending
// at 10 frames/s while the human takes 60 s (600 frames join the prompt),
// the answer comes, then 30 s of frames the memory now knows. Labels: the
// robot is competent in even environments. Both memories are scanned exactly
// (no HNSW graphs: approximate_above is raised past their size) so the
// comparison is the rows' cost alone.
//
//   build/bench/fleet_memory_bench [--robots N] [--visits N] [--wait N] [--probes N]

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench/clustered_environments.h"
#include "ontology/sqlite_store.h"
#include "reasoning/competence_service.h"
#include "reasoning/semantic_space.h"
#include "wordvec/word_vectors.h"

namespace kenning {
namespace {

namespace fs = std::filesystem;

constexpr int kDim = 1280, kEnvironments = 15, kPerEnvironment = 200;
constexpr float kSpread = 0.5f, kJitter = 0.01f;  // jitter = 0.02 × spread

struct Options {
  int robots = 10, visits = 20, wait = 600, after = 300, probes = 500;
};

struct Result {
  size_t rows = 0;
  double assess_us_median = 0;
  int asked = 0, wrong = 0, unsafe = 0, decided = 0;
  std::vector<int> probe_actions;
};

using bench::Around;

[[noreturn]] void Die(const Status& s) {
  std::fprintf(stderr, "fleet_memory_bench: %s\n", s.ToString().c_str());
  std::exit(1);
}

Result Day(double merge, const Options& o, const fs::path& dir) {
  std::mt19937 rng(11);
  std::normal_distribution<float> normal;
  std::vector<search::Vector> centres;
  std::vector<reasoning::EnvironmentImages> envs = bench::ClusteredEnvironments(
      kEnvironments, kPerEnvironment, kDim, kSpread, rng, normal, &centres);
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream words(dir / "words.txt");
    for (int e = 0; e < kEnvironments; ++e) {
      words << "env" << e;
      for (int j = 0; j < 8; ++j) words << ' ' << normal(rng);
      words << '\n';
    }
  }
  auto vectors = wordvec::WordVectors::Load(dir / "words.txt", wordvec::VectorFormat::kGlove);
  if (!vectors.ok()) Die(vectors.status());
  reasoning::SemanticSpace semantic(*vectors);
  auto store = ontology::SqliteStore::OpenDataDir(dir / "data");
  if (!store.ok()) Die(store.status());
  reasoning::ServiceOptions so;
  so.method = reasoning::DefaultMethod();
  so.method.merge_fraction = merge;
  so.method.memory_index.approximate_above = 1 << 30;
  so.references = envs;
  so.references_name = "clusters";
  so.embedder = "bench";
  so.semantic = &semantic;
  so.audit_assessments = false;
  auto service = reasoning::CompetenceService::Create(**store, std::move(so));
  if (!service.ok()) Die(service.status());
  const ontology::Actor human{"bench", "expert"};

  Result r;
  std::vector<search::Vector> views;
  for (int robot = 0; robot < o.robots; ++robot) {
    reasoning::Frame frame;
    frame.robot = "robot-" + std::to_string(robot);
    for (int v = 0; v < o.visits; ++v) {
      frame.session = "visit-" + std::to_string(v);
      const int e = static_cast<int>(rng() % kEnvironments);
      const bool competent = e % 2 == 0;
      const search::Vector view = Around(centres[static_cast<size_t>(e)], rng, kSpread);
      views.push_back(view);
      std::optional<int64_t> prompt;
      for (int f = 0; f < 1 + o.wait + o.after; ++f) {
        frame.embedding = Around(view, rng, kJitter);
        auto a = (*service)->Assess(frame, human);
        if (!a.ok()) Die(a.status());
        if (a->decision.action == reasoning::Action::kAskHuman) {
          if (a->prompt && a->prompt->created) {
            r.asked += 1;
            if (!prompt) prompt = a->prompt->id;
          }
        } else {
          r.decided += 1;
          r.wrong += (a->decision.verdict == reasoning::Verdict::kCompetent) != competent ? 1 : 0;
          r.unsafe += !competent && a->decision.action == reasoning::Action::kContinue ? 1 : 0;
        }
        if (prompt && f == o.wait) {
          auto answered = (*service)->Answer(*prompt, competent, "", human);
          if (!answered.ok()) Die(answered.status());
          prompt.reset();
        }
      }
    }
  }
  for (const auto& [skill, model] : (*service)->snapshot()->skills) r.rows += model.memory->size();

  // The cost of one frame against the memory the day left, and its answer.
  std::vector<double> us;
  reasoning::Frame probe;
  probe.robot = "probe";
  for (int i = 0; i < o.probes; ++i) {
    probe.session = "probe-" + std::to_string(i);
    probe.embedding = Around(views[static_cast<size_t>(i) % views.size()], rng, kJitter);
    const auto start = std::chrono::steady_clock::now();
    auto a = (*service)->Assess(probe, human);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
                     .count());
    if (!a.ok()) Die(a.status());
    r.probe_actions.push_back(static_cast<int>(a->decision.action));
  }
  std::nth_element(us.begin(), us.begin() + static_cast<long>(us.size() / 2), us.end());
  r.assess_us_median = us[us.size() / 2];
  service->reset();
  store->reset();
  fs::remove_all(dir);
  return r;
}

}  // namespace
}  // namespace kenning

int main(int argc, char** argv) {
  kenning::Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const int value = std::atoi(argv[i + 1]);
    if (key == "--robots")
      o.robots = value;
    else if (key == "--visits")
      o.visits = value;
    else if (key == "--wait")
      o.wait = value;
    else if (key == "--probes")
      o.probes = value;
    else {
      std::fprintf(stderr, "fleet_memory_bench: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  const auto dir =
      std::filesystem::temp_directory_path() / ("kenning-fleet-bench-" + std::to_string(getpid()));
  const kenning::Result merged = kenning::Day(0.1, o, dir);
  const kenning::Result every = kenning::Day(0.0, o, dir);
  int same = 0;
  for (size_t i = 0; i < merged.probe_actions.size(); ++i) {
    same += merged.probe_actions[i] == every.probe_actions[i] ? 1 : 0;
  }
  std::printf("%d robots x %d visits, %d frames waiting per prompt, %d probes\n", o.robots,
              o.visits, o.wait, o.probes);
  std::printf("| memory | rows | assess median | asked | wrong | unsafe | decided |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& [name, r] :
       {std::pair{"merge 0.1 (default)", merged}, std::pair{"every frame (merge=0)", every}}) {
    std::printf("| %s | %zu | %.0f us | %d | %d | %d | %d |\n", name, r.rows, r.assess_us_median,
                r.asked, r.wrong, r.unsafe, r.decided);
  }
  std::printf("probes with the same action: %d of %zu\n", same, merged.probe_actions.size());
  return 0;
}
