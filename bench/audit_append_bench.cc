// The audit append rate: rows a second that Store::AppendAudits writes in the
// audit batcher's groups (server/audit_batcher.h: one transaction a group of
// up to 512 rows), on SQLite in a temporary folder and, when
// KENNING_BENCH_POSTGRES names a PostgreSQL database (bench/fleet_bench.sh
// starts one), on PostgreSQL. Each row is shaped like an assessment's: about
// 1 kB of details.
//
//   build/bench/audit_append_bench [--benchmark_filter=...]

#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ontology/postgres/postgres_store.h"
#include "ontology/sqlite_store.h"

namespace kenning {
namespace {

// An assessment's audit details, about 1 kB (reasoning/assessment_record.h).
std::string AssessmentDetails(int i) {
  std::string nearest;
  for (int k = 0; k < 8; ++k) {
    nearest += (k ? "," : "") + std::string("{\"id\":") + std::to_string(1000 + k) +
               ",\"distance\":0.8" + std::to_string(k) + ",\"label\":\"competent\"}";
  }
  return "{\"inputs\":{\"robot\":\"robot-" + std::to_string(i % 16) +
         "\",\"session\":\"drive\",\"skill\":\"default\",\"embedding_sha256\":"
         "\"9f2c4e1a7b3d5f60819a2b3c4d5e6f708192a3b4c5d6e7f8091a2b3c4d5e6f70\",\"dim\":1280},"
         "\"outputs\":{\"known\":{\"p\":0.93,\"nearest\":[" +
         nearest +
         "]},\"competence\":{\"p\":0.91,\"verdict\":\"competent\",\"source\":\"memory\"},"
         "\"action\":\"continue\"},\"method\":\"default\",\"versions\":{\"embedder\":"
         "\"mobilenetv2 mobilenetv2-12-int8\",\"references\":\"scene15/train (15 environments, "
         "1500 images)\",\"knowledge\":\"3 statements, 375 relations @03bf8e82f245\"}}";
}

void AppendGroups(benchmark::State& state, ontology::Store& store) {
  const size_t group = static_cast<size_t>(state.range(0));
  std::vector<ontology::AuditEntry> entries;
  for (size_t i = 0; i < group; ++i) {
    ontology::AuditEntry e{"robot-1", "robot", "assess", "robot", "robot-1"};
    e.details_json = AssessmentDetails(static_cast<int>(i));
    entries.push_back(std::move(e));
  }
  for (auto _ : state) {
    auto seqs = store.AppendAudits(entries);
    if (!seqs.ok()) {
      state.SkipWithError(seqs.status().ToString().c_str());
      return;
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(group));
}

void BM_AppendAuditsSqlite(benchmark::State& state) {
  std::string dir = (std::filesystem::temp_directory_path() / "kenning-audit-XXXXXX").string();
  if (mkdtemp(dir.data()) == nullptr) {
    state.SkipWithError("mkdtemp failed");
    return;
  }
  {
    auto store = ontology::SqliteStore::OpenDataDir(dir);
    if (!store.ok()) {
      state.SkipWithError(store.status().ToString().c_str());
    } else {
      AppendGroups(state, **store);
    }
  }
  std::filesystem::remove_all(dir);
}

void BM_AppendAuditsPostgres(benchmark::State& state) {
  const char* uri = std::getenv("KENNING_BENCH_POSTGRES");
  if (uri == nullptr || *uri == '\0') {
    state.SkipWithError("set KENNING_BENCH_POSTGRES to a database URI (bench/fleet_bench.sh)");
    return;
  }
  auto store = ontology::PostgresStore::Open(uri);
  if (!store.ok()) {
    state.SkipWithError(store.status().ToString().c_str());
    return;
  }
  AppendGroups(state, **store);
}

BENCHMARK(BM_AppendAuditsSqlite)->Arg(1)->Arg(64)->Arg(512)->UseRealTime();
BENCHMARK(BM_AppendAuditsPostgres)->Arg(1)->Arg(64)->Arg(512)->UseRealTime();

}  // namespace
}  // namespace kenning

BENCHMARK_MAIN();
