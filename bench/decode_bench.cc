// The robot's per-frame body: 1280 numbers as "%.4f" (bench/wrk/assess.lua's
// frame), split by the server's fast path and, for comparison, parsed whole
// by nlohmann::json. And the other per-request work around an assessment: its
// audit row (reasoning/assessment_record.h), whole and the embedding's digest
// alone, the response's JSON (server/assessment_json.h, built and written), and the store's check
// of that row's details: parsed whole (ParseJson, as the store did) against validated without
// building it (CheckJsonObject).
#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <random>
#include <string>

#include "base/sha256.h"
#include "ontology/json_mapping.h"
#include "reasoning/assessment_record.h"
#include "server/assessment_json.h"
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

// A frame of 1280 numbers decided by a statement of the sum rule with five
// terms: the largest row an assessment writes.
std::pair<kenning::reasoning::Frame, kenning::reasoning::Assessment> Decided() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  kenning::reasoning::Frame frame;
  frame.robot = "wrk-robot";
  frame.session = "bench";
  frame.embedding = kenning::search::Vector(1280);
  for (int i = 0; i < 1280; ++i) frame.embedding[i] = uniform(rng);
  kenning::reasoning::Assessment a;
  a.id = "a1797893192631-17";
  a.robot = frame.robot;
  a.skill = "default";
  a.session = frame.session;
  a.known = {0.62,    true, 12, 0.31, true, 1, 0.62, kenning::reasoning::Verdict::kCompetent,
             "memory"};
  a.known_threshold = a.continue_threshold = 0.5;
  a.expert_threshold = 0.3;
  a.expert.has_statements = true;
  a.expert.p_incompetent = 0.72;
  a.expert.applies = true;
  a.expert.explanation = {3,    "not competent in nature",      false, "forest", 0.8, 0.9,
                          0.72, "forest is_a nature (kenning)", "sum", {}};
  for (const char* e : {"forest", "coast", "mountain", "opencountry", "highway"}) {
    a.expert.explanation.terms.push_back({e, 0.15, 0.9});
  }
  a.decision = {kenning::reasoning::Action::kRequestAssistance,
                kenning::reasoning::Verdict::kIncompetent, -0.72, "expert"};
  a.versions = {"default",
                "wink-100d.kvec@ee21d840774c",
                "mobilenetv2/onnx:83530ad811bc",
                "scene15/train (15 environments, 2985 images)",
                "S*=0.743 scale=0.933 n=2985 continue_weight=1",
                "1 statements, 400 relations"};
  return {frame, a};
}

void BM_AssessmentAuditRow(benchmark::State& state) {
  const auto [frame, a] = Decided();
  const kenning::ontology::Actor actor{"wrk-robot", "robot"};
  for (auto _ : state) {
    auto entry =
        kenning::reasoning::AssessmentAuditEntry(frame, a, actor, "2026-12-21T22:50:00.000Z");
    benchmark::DoNotOptimize(entry);
  }
}
BENCHMARK(BM_AssessmentAuditRow);

void BM_AssessmentResponse(benchmark::State& state) {
  const auto [frame, a] = Decided();
  for (auto _ : state) {
    nlohmann::json j = kenning::server::ToJson(a, "2026-12-21T22:50:00.000Z");
    j["audit"] = "queued";
    benchmark::DoNotOptimize(j.dump());
  }
}
BENCHMARK(BM_AssessmentResponse);

void BM_EmbeddingDigest(benchmark::State& state) {
  const auto [frame, a] = Decided();
  for (auto _ : state) {
    kenning::Sha256 h;
    h.Update(frame.embedding.data(), sizeof(float) * 1280);
    benchmark::DoNotOptimize(h.Final());
  }
}
BENCHMARK(BM_EmbeddingDigest);

// The details of the audit row above, as the store receives them.
std::string AuditDetails() {
  const auto [frame, a] = Decided();
  return kenning::reasoning::AssessmentAuditEntry(frame, a, {"wrk-robot", "robot"},
                                                  "2026-12-21T22:50:00.000Z")
      .details_json;
}

void BM_AuditDetailsParse(benchmark::State& state) {
  const std::string details = AuditDetails();
  for (auto _ : state) {
    auto parsed = kenning::ontology::ParseJson(details, "the audit details");
    benchmark::DoNotOptimize(parsed.ok() && parsed->is_object());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * details.size()));
}
BENCHMARK(BM_AuditDetailsParse);

void BM_AuditDetailsCheck(benchmark::State& state) {
  const std::string details = AuditDetails();
  for (auto _ : state) {
    benchmark::DoNotOptimize(kenning::ontology::CheckJsonObject(details, "the audit details"));
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * details.size()));
}
BENCHMARK(BM_AuditDetailsCheck);

BENCHMARK_MAIN();
