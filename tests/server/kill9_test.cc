// kill -9 of the real `kenning serve` under 50 concurrent HTTP writers
// (prompt answers and statement edits), again and again: every write that
// was answered 2xx must be there after the restart, with a verifying audit
// trail. KENNING_KILL9_ROUNDS sets the number of kills (bench/fault/kill9.sh
// runs 50); the restart-time measurement runs only when
// KENNING_FAULT_BENCH_MEMORY names a memory size (KENNING_FAULT_DIM: the
// embedding length, 64 by default).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <random>
#include <thread>

#include "ontology/sqlite_store.h"
#include "tests/kenning_binary.h"
#include "tests/ontology/raw_db.h"
#include "tests/ontology/temp_dir.h"
#include "tests/server/axis_references.h"
#include "tests/server/http_client.h"
#include "tests/server/serve_process.h"
#include "vision/gist_embedder.h"

namespace kenning::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kWriters = 50;

int EnvInt(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? std::atoi(value) : fallback;
}

std::string StatementPath(int64_t id) { return "/v1/statements/" + std::to_string(id); }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// What the writers were told was stored, collected over one server life.
struct Acks {
  std::mutex mu;
  std::vector<int64_t> prompts;         // answered 200
  std::vector<int64_t> versions;        // per writer: last version answered 200
  std::vector<std::string> unexpected;  // any answer but 2xx, 409 or no answer
  std::atomic<int64_t> total{0};
};

class Kill9Test : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(KenningBinary())) GTEST_SKIP() << "build the kenning executable first";
    dim_ = EnvInt("KENNING_FAULT_DIM", 64);
    data_ = dir_.path() / "data";
    refs_ = WriteAxisReferences(dir_.path(), dim_, 7);
    ASSERT_FALSE(refs_.empty());
    auto store = ontology::SqliteStore::OpenDataDir(data_);
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    for (int w = 0; w < kWriters; ++w) {
      auto robot = (*store)->CreateToken("r" + std::to_string(w), ontology::Role::kRobot, "",
                                         ontology::LocalOperator());
      ASSERT_TRUE(robot.ok());
      robots_.push_back(robot->plaintext);
      auto s = (*store)->CreateStatement(
          {ontology::Polarity::kNotCompetent, "forest", "", {}, "", ""}, {"alice", "expert"});
      ASSERT_TRUE(s.ok()) << s.status().ToString();
      statements_.push_back(s->id);
    }
    auto expert =
        (*store)->CreateToken("alice", ontology::Role::kExpert, "", ontology::LocalOperator());
    auto auditor =
        (*store)->CreateToken("audrey", ontology::Role::kAuditor, "", ontology::LocalOperator());
    ASSERT_TRUE(expert.ok() && auditor.ok());
    expert_ = expert->plaintext;
    auditor_ = auditor->plaintext;
  }

  std::vector<std::string> ServeArgs(const std::string& vectors) const {
    return {"--data",     data_.string(), "--vectors",    vectors,
            "--embedder", "gist",         "--references", refs_.string()};
  }

  // One writer until the server stops answering: assess a fresh frame,
  // answer the prompt it raised, edit its own statement.
  void Write(int writer, const HttpClient& client, Acks& acks, uint32_t seed) {
    std::mt19937 random(seed);
    const std::string path = StatementPath(statements_[writer]);
    HttpResult current = client.Get(path, expert_);
    if (current.status != 200) return;
    int64_t version = current.json()["version"];
    auto unexpected = [&](const std::string& what, const HttpResult& r) {
      std::lock_guard<std::mutex> lock(acks.mu);
      acks.unexpected.push_back(what + " " + std::to_string(r.status) + " " + r.body);
    };
    for (int i = 0;; ++i) {
      json frame = {{"robot", "r" + std::to_string(writer)},
                    {"session", "kill9"},
                    {"embedding", RandomDirection(random, dim_)}};
      HttpResult a = client.Post("/v1/assess", frame, robots_[writer]);
      if (a.status == 0) return;
      if (a.status != 200) unexpected("assess", a);
      json assessment = a.json();
      if (a.status == 200 && assessment.contains("prompt")) {
        const int64_t id = assessment["prompt"]["id"];
        HttpResult r = client.Post("/v1/prompts/" + std::to_string(id) + "/answer",
                                   {{"competent", i % 2 == 0}}, expert_);
        if (r.status == 0) return;
        if (r.status == 200) {
          std::lock_guard<std::mutex> lock(acks.mu);
          acks.prompts.push_back(id);
          ++acks.total;
        } else if (r.status != 409) {  // 409: a frame that joined an answered prompt
          unexpected("answer", r);
        }
      }
      json edit = {{"polarity", i % 2 == 0 ? "competent" : "not_competent"},
                   {"concept", "forest"},
                   {"version", version}};
      HttpResult r = client.Put(path, edit, expert_);
      if (r.status == 0) return;
      if (r.status == 200) {
        version = r.json()["version"];
        std::lock_guard<std::mutex> lock(acks.mu);
        acks.versions[writer] = version;
        ++acks.total;
      } else {
        unexpected("edit", r);
      }
    }
  }

  // Checks through the restarted server that everything in `acks` is
  // there; returns how many acknowledged writes are missing.
  int64_t Lost(const HttpClient& client, const Acks& acks) {
    int64_t lost = 0;
    for (int64_t id : acks.prompts) {
      HttpResult p = client.Get("/v1/prompts/" + std::to_string(id), expert_);
      if (p.status != 200 || p.json()["status"] != "answered") {
        ++lost;
        ADD_FAILURE() << "acknowledged answer to prompt " << id << " lost: " << p.body;
      }
    }
    for (int w = 0; w < kWriters; ++w) {
      HttpResult s = client.Get(StatementPath(statements_[w]), expert_);
      if (s.status != 200 || s.json()["version"].get<int64_t>() < acks.versions[w]) {
        ++lost;
        ADD_FAILURE() << "statement " << statements_[w] << " acknowledged at version "
                      << acks.versions[w] << ", now " << s.body;
      }
    }
    return lost;
  }

  ontology::TempDir dir_;
  fs::path data_, refs_;
  int dim_ = 64;
  std::vector<std::string> robots_;
  std::vector<int64_t> statements_;
  std::string expert_, auditor_;
};

TEST_F(Kill9Test, AcknowledgedWritesSurviveKill9Under50Writers) {
  const int rounds = EnvInt("KENNING_KILL9_ROUNDS", 4);
  const std::string vectors = KENNING_TEST_DATA "/vectors/small.glove.txt";
  std::mt19937 random(20240602);
  std::uniform_int_distribution<int> delay_ms(0, 700);
  std::vector<int64_t> all_prompts;
  std::vector<int64_t> versions(kWriters, 1);
  std::vector<double> restart_s;
  int64_t acknowledged = 0, lost = 0;
  ServeProcess server;
  for (int round = 0; round <= rounds; ++round) {
    SCOPED_TRACE("life " + std::to_string(round));
    ASSERT_TRUE(server.Start(ServeArgs(vectors), dir_.path() / "serve.log")) << server.Log();
    if (round > 0) restart_s.push_back(server.startup().count());
    HttpClient client(server.port());
    Acks before;
    before.prompts = all_prompts;
    before.versions = versions;
    lost += Lost(client, before);
    HttpResult verify = client.Get("/v1/audit/verify", auditor_);
    ASSERT_EQ(verify.status, 200) << verify.body;
    ASSERT_TRUE(verify.json()["ok"].get<bool>()) << verify.body;
    if (round == rounds) break;

    Acks acks;
    acks.versions = versions;
    std::vector<std::thread> writers;
    for (int w = 0; w < kWriters; ++w) {
      writers.emplace_back([&, w, seed = random()] { Write(w, client, acks, seed); });
    }
    // Kill at a random moment once writes are being acknowledged.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (acks.total.load() < kWriters && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(random)));
    const bool killed = server.Kill();
    for (std::thread& t : writers) t.join();  // they stop once the server is gone
    ASSERT_TRUE(killed) << "the server had exited before the kill:\n" << server.Log();
    EXPECT_TRUE(acks.unexpected.empty())
        << acks.unexpected.size() << " unexpected answers, first: " << acks.unexpected.front();
    EXPECT_GT(acks.total.load(), 0);
    acknowledged += acks.total.load();
    all_prompts.insert(all_prompts.end(), acks.prompts.begin(), acks.prompts.end());
    versions = acks.versions;
    ontology::RawDb raw(data_ / "kenning.db");
    ASSERT_EQ(raw.Text("PRAGMA integrity_check"), "ok");
  }
  EXPECT_EQ(server.Terminate(), 0) << server.Log();
  EXPECT_EQ(lost, 0);
  // The store itself, with the server gone: one memory entry per answer.
  auto store = ontology::SqliteStore::OpenExistingDataDir(data_);
  ASSERT_TRUE(store.ok());
  for (int64_t id : all_prompts) {
    auto p = (*store)->GetPrompt(id);
    ASSERT_TRUE(p.ok() && p->experience_id.has_value()) << id;
  }
  auto audit = (*store)->VerifyAudit();
  ASSERT_TRUE(audit.ok() && audit->ok);
  std::printf(
      "kill9: %d kills of kenning serve under %d writers, %lld writes acknowledged "
      "(%zu answers, the rest statement edits), %lld lost; restart %.3f s median, "
      "%.3f s max; %lld audit rows verify\n",
      rounds, kWriters, static_cast<long long>(acknowledged), all_prompts.size(),
      static_cast<long long>(lost), Median(restart_s),
      restart_s.empty() ? 0.0 : *std::max_element(restart_s.begin(), restart_s.end()),
      static_cast<long long>(audit->rows));
}

// Restart time with the default word vectors and a large memory, created
// through the store: a clean restart and one after kill -9.
TEST_F(Kill9Test, RestartTimeWithALargeMemory) {
  const int entries = EnvInt("KENNING_FAULT_BENCH_MEMORY", 0);
  if (entries <= 0) GTEST_SKIP() << "set KENNING_FAULT_BENCH_MEMORY (bench/fault/kill9.sh)";
  const fs::path vectors = fs::path(KENNING_SOURCE_DIR) / "var/vectors/wink-100d.kvec";
  if (!fs::exists(vectors)) GTEST_SKIP() << "no " << vectors << "; run scripts/setup";
  {
    auto store = ontology::SqliteStore::OpenDataDir(data_);
    ASSERT_TRUE(store.ok());
    std::mt19937 random(3);
    const std::string embedder = "gist " + vision::GistEmbedder().version();
    const auto start = std::chrono::steady_clock::now();
    for (int done = 0; done < entries;) {
      std::vector<ontology::ExperienceDraft> batch;
      for (; done < entries && batch.size() < 1000; ++done) {
        ontology::ExperienceDraft d;
        d.embedding = RandomDirection(random, dim_);
        d.embedder = embedder;
        d.competent = done % 3 != 0;
        d.robot = "bench";
        batch.push_back(std::move(d));
      }
      ASSERT_TRUE((*store)->AddExperiences(batch, ontology::LocalOperator()).ok());
    }
    std::printf("restart bench: %d memory entries (%d-d) written in %.1f s\n", entries, dim_,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  ServeProcess server;
  std::vector<double> clean, after_kill;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(server.Start(ServeArgs(vectors.string()), dir_.path() / "serve.log",
                             std::chrono::seconds(600)))
        << server.Log();
    clean.push_back(server.startup().count());
    HttpResult info = HttpClient(server.port()).Get("/v1/info", auditor_);
    ASSERT_EQ(info.json()["counts"]["memory"], entries) << info.body;
    ASSERT_EQ(server.Terminate(), 0);
    ASSERT_TRUE(server.Start(ServeArgs(vectors.string()), dir_.path() / "serve.log",
                             std::chrono::seconds(600)));
    ASSERT_TRUE(server.Kill());
    ASSERT_TRUE(server.Start(ServeArgs(vectors.string()), dir_.path() / "serve.log",
                             std::chrono::seconds(600)));
    after_kill.push_back(server.startup().count());
    ASSERT_TRUE(server.Kill());
  }
  std::printf(
      "restart bench: wink-100d vectors, %d memory entries: start to ready %.2f s "
      "median (clean stop before), %.2f s median (after kill -9)\n",
      entries, Median(clean), Median(after_kill));
}

}  // namespace
}  // namespace kenning::testing
