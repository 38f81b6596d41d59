// Writes that wait for the store's writer at the same time share one commit
// (SqlStore's group commit): each still succeeds or fails on its own, and a
// failing one leaves no trace. And the SQLite store still copies its WAL back
// into the database file while it runs.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include "ontology/sqlite_store.h"
#include "tests/ontology/store_backends.h"
#include "tests/ontology/temp_dir.h"

namespace kenning::ontology {
namespace {

using namespace std::chrono_literals;

class StoreGroupCommitTest : public StoreTest {};

const Actor kRobot{"robot-1", "robot"};

PromptDraft Prompt() {
  PromptDraft d;
  d.robot = "robot-1";
  d.skill = "person detection";
  d.session = "s1";
  d.embedding = {0.5f, -1.25f, 3.0f};
  d.embedder = "toy@1";
  d.p_known = 0.25;
  d.context_json = "{}";
  return d;
}

ObservationDraft Observation(int64_t prompt_id, float x) {
  ObservationDraft d;
  d.robot = "robot-1";
  d.session = "s1";
  d.skill = "person detection";
  d.embedding = {x, 0.0f, 1.0f};
  d.embedder = "toy@1";
  d.assessment_id = "a-" + std::to_string(x);
  d.prompt_id = prompt_id;
  return d;
}

// Another connection holds the database's write lock, so the store's writes
// queue: the first waits for the lock, the ones after it wait for the first
// and then go in together. The one naming a prompt that does not exist fails
// with NotFound; the others are committed, and only theirs are audited.
TEST_P(StoreGroupCommitTest, QueuedWritesCommitTogetherAndAFailingOneFailsAlone) {
  auto store = OpenStore();
  auto prompt = store->CreatePrompt(Prompt(), kRobot);
  ASSERT_TRUE(prompt.ok()) << prompt.status().ToString();
  const int64_t id = prompt->id;
  auto raw = Raw();
  raw->Exec(backend() == Backend::kSqlite
                ? "BEGIN IMMEDIATE"
                : "BEGIN; SELECT rows FROM audit_head WHERE id = 1 FOR UPDATE");
  auto first = std::async(std::launch::async,
                          [&] { return store->AddObservation(Observation(id, 1), kRobot); });
  std::this_thread::sleep_for(200ms);  // the first is waiting for the lock now
  auto good = std::async(std::launch::async,
                         [&] { return store->AddObservation(Observation(id, 2), kRobot); });
  auto bad = std::async(std::launch::async,
                        [&] { return store->AddObservation(Observation(id + 1000, 3), kRobot); });
  auto experience = std::async(std::launch::async, [&] {
    ExperienceDraft d;
    d.skill = "person detection";
    d.embedding = {4.0f, 0.0f, 1.0f};
    d.competent = true;
    return store->AddExperience(d, kRobot);
  });
  std::this_thread::sleep_for(200ms);  // and the others behind it
  EXPECT_EQ(first.wait_for(0s), std::future_status::timeout) << "a write passed another's lock";
  raw->Exec("COMMIT");

  EXPECT_TRUE(first.get().ok());
  EXPECT_TRUE(good.get().ok());
  StatusOr<int64_t> refused = bad.get();
  EXPECT_EQ(refused.status().code(), StatusCode::kNotFound) << refused.status().ToString();
  EXPECT_TRUE(experience.get().ok());

  EXPECT_EQ(raw->Text("SELECT count(*) FROM observations WHERE prompt_id = " + std::to_string(id)),
            "2");
  EXPECT_EQ(raw->Text("SELECT count(*) FROM observations"), "2");
  EXPECT_EQ(raw->Text("SELECT count(*) FROM audit_log WHERE action = 'observation.add'"), "2");
  EXPECT_EQ(store->ListExperiences("person detection")->size(), 1u);
  auto audit = store->VerifyAudit();
  ASSERT_TRUE(audit.ok());
  EXPECT_TRUE(audit->ok);
}

// Many threads writing at once: every write lands once, the audit chain is
// whole (one row a write after the prompt's).
TEST_P(StoreGroupCommitTest, ConcurrentWritersAllLandOnceInOneUnbrokenChain) {
  auto store = OpenStore();
  auto prompt = store->CreatePrompt(Prompt(), kRobot);
  ASSERT_TRUE(prompt.ok());
  const auto before = store->AuditHeadSeq();
  ASSERT_TRUE(before.ok());
  constexpr int kThreads = 8, kEach = 25;
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        if (!store->AddObservation(Observation(prompt->id, float(t * kEach + i)), kRobot).ok())
          ++failures;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(failures, 0);
  auto raw = Raw();
  EXPECT_EQ(raw->Text("SELECT count(*) FROM observations"), std::to_string(kThreads * kEach));
  EXPECT_EQ(raw->Text("SELECT count(DISTINCT assessment_id) FROM observations"),
            std::to_string(kThreads * kEach));
  EXPECT_EQ(*store->AuditHeadSeq(), *before + kThreads * kEach);
  EXPECT_TRUE(store->VerifyAudit()->ok);
}

KENNING_STORE_TESTS(StoreGroupCommitTest);

// SQLite's WAL holds every commit until a checkpoint copies it into the
// database file, which SQLite does inside the commit that takes the WAL past
// 1,000 pages; group commits must leave that working, so the file grows while
// the store is open. Without checkpoints it would stay as it was until the
// last connection closed, and the WAL would grow without bound.
TEST(SqliteCheckpointTest, TheWalIsCopiedIntoTheDatabaseFileWhileTheStoreRuns) {
  TempDir dir;
  auto opened = SqliteStore::OpenDataDir(dir.path());
  ASSERT_TRUE(opened.ok()) << opened.status().ToString();
  std::unique_ptr<SqliteStore> store = *std::move(opened);
  const std::filesystem::path file = store->path();
  const auto empty = std::filesystem::file_size(file);
  // 2,000 experiences of 1,280 floats: 10 MB, about 2,500 pages of 4 kB.
  std::vector<ExperienceDraft> drafts(100);
  for (int batch = 0; batch < 20; ++batch) {
    for (size_t i = 0; i < drafts.size(); ++i) {
      drafts[i].embedding.assign(1280, float(batch * 100 + i));
      drafts[i].competent = i % 2 == 0;
    }
    ASSERT_TRUE(store->AddExperiences(drafts, kRobot).ok());
  }
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::filesystem::file_size(file) < empty + 4'000'000 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GE(std::filesystem::file_size(file), empty + 4'000'000)
      << "the database file stayed at " << std::filesystem::file_size(file) << " bytes";
  EXPECT_EQ(store->ListExperiences("")->size(), 2000u);
}

}  // namespace
}  // namespace kenning::ontology
