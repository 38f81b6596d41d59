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

class StoreGroupCommitTest : public StoreTest {
 protected:
  //! Another connection that holds the database's write lock until it commits.
  std::unique_ptr<RawSql> HoldTheWriteLock() {
    auto raw = Raw();
    raw->Exec(backend() == Backend::kSqlite
                  ? "BEGIN IMMEDIATE"
                  : "BEGIN; SELECT rows FROM audit_head WHERE id = 1 FOR UPDATE");
    return raw;
  }
};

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

ObservationDraft Joining(int64_t prompt_id, float x) {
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
  auto raw = HoldTheWriteLock();
  auto first =
      std::async(std::launch::async, [&] { return store->AddObservation(Joining(id, 1), kRobot); });
  std::this_thread::sleep_for(200ms);  // the first is waiting for the lock now
  auto good =
      std::async(std::launch::async, [&] { return store->AddObservation(Joining(id, 2), kRobot); });
  auto bad = std::async(std::launch::async,
                        [&] { return store->AddObservation(Joining(id + 1000, 3), kRobot); });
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
        if (!store->AddObservation(Joining(prompt->id, float(t * kEach + i)), kRobot).ok())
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

// A queued observation returns while another connection holds the write
// lock (it waits for nothing), and an answer to its prompt started after it
// takes it: the answer commits after the queued write, in the same line.
TEST_P(StoreGroupCommitTest, AQueuedObservationWaitsForNothingAndAnAnswerAfterItTakesIt) {
  auto store = OpenStore();
  auto prompt = store->CreatePrompt(Prompt(), kRobot);
  ASSERT_TRUE(prompt.ok()) << prompt.status().ToString();
  const int64_t id = prompt->id;
  auto raw = HoldTheWriteLock();
  std::promise<Status> written;
  const auto before = std::chrono::steady_clock::now();
  ASSERT_TRUE(
      store
          ->QueueObservation(Joining(id, 7), kRobot, [&](const Status& s) { written.set_value(s); })
          .ok());
  EXPECT_LT(std::chrono::steady_clock::now() - before, 100ms) << "the queued write waited";
  std::future<Status> done = written.get_future();
  std::vector<Observation> seen;
  auto answer = std::async(std::launch::async, [&] {
    return store->AnswerPrompt(
        id, {true, ""},
        [&](const FeedbackPrompt&, const std::vector<Observation>& observations)
            -> StatusOr<std::vector<ExperienceDraft>> {
          seen = observations;
          return std::vector<ExperienceDraft>{};
        },
        Actor{"alice", "expert"});
  });
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(done.wait_for(0s), std::future_status::timeout) << "written past another's lock";
  raw->Exec("COMMIT");

  ASSERT_EQ(done.wait_for(20s), std::future_status::ready);
  EXPECT_TRUE(done.get().ok());
  auto answered = answer.get();
  ASSERT_TRUE(answered.ok()) << answered.status().ToString();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].embedding, (std::vector<float>{7.0f, 0.0f, 1.0f}));
  EXPECT_EQ(seen[0].assessment_id, "a-7.000000");
  EXPECT_EQ(raw->Text("SELECT count(*) FROM audit_log WHERE action = 'observation.add'"), "1");
  EXPECT_TRUE(store->VerifyAudit()->ok);
}

// Queued after its prompt was answered: the write is refused as
// AddObservation refuses it, told to the callback, and leaves nothing. A
// draft that is wrong in itself is refused at once, with no callback.
TEST_P(StoreGroupCommitTest, AQueuedObservationOfAnAnsweredPromptIsRefusedToItsCallback) {
  auto store = OpenStore();
  auto prompt = store->CreatePrompt(Prompt(), kRobot);
  ASSERT_TRUE(prompt.ok());
  auto no_experiences = [](const FeedbackPrompt&, const std::vector<Observation>&)
      -> StatusOr<std::vector<ExperienceDraft>> { return std::vector<ExperienceDraft>{}; };
  ASSERT_TRUE(
      store->AnswerPrompt(prompt->id, {false, ""}, no_experiences, Actor{"alice", "expert"}).ok());
  std::promise<Status> written;
  ASSERT_TRUE(store
                  ->QueueObservation(Joining(prompt->id, 1), kRobot,
                                     [&](const Status& s) { written.set_value(s); })
                  .ok());
  std::future<Status> done = written.get_future();
  ASSERT_EQ(done.wait_for(20s), std::future_status::ready);
  EXPECT_EQ(done.get().code(), StatusCode::kFailedPrecondition);

  ObservationDraft empty = Joining(prompt->id, 2);
  empty.embedding.clear();
  bool called = false;
  EXPECT_EQ(store->QueueObservation(empty, kRobot, [&](const Status&) { called = true; }).code(),
            StatusCode::kInvalidArgument);
  store.reset();  // every queued write settled
  EXPECT_FALSE(called);
  EXPECT_EQ(Raw()->Text("SELECT count(*) FROM observations"), "0");
}

// Closing the store writes what is queued first: nothing accepted is lost
// by an orderly shutdown, and the chain stays whole.
TEST_P(StoreGroupCommitTest, ClosingTheStoreWritesTheQueuedObservations) {
  int64_t id = 0;
  std::atomic<int> ok{0};
  {
    auto store = OpenStore();
    auto prompt = store->CreatePrompt(Prompt(), kRobot);
    ASSERT_TRUE(prompt.ok());
    id = prompt->id;
    for (int i = 0; i < 200; ++i) {
      ASSERT_TRUE(store
                      ->QueueObservation(Joining(id, float(i)), kRobot,
                                         [&](const Status& s) { ok += s.ok(); })
                      .ok());
    }
  }
  EXPECT_EQ(ok, 200);
  EXPECT_EQ(
      Raw()->Text("SELECT count(*) FROM observations WHERE prompt_id = " + std::to_string(id)),
      "200");
  EXPECT_EQ(Raw()->Text("SELECT count(DISTINCT assessment_id) FROM observations"), "200");
  auto reopened = OpenStore();
  EXPECT_TRUE(reopened->VerifyAudit()->ok);
}

// A store that does not keep up (another connection holds its lock) takes
// 10,000 queued observations and refuses the next one as Unavailable, with
// nothing queued; once the lock is let go every accepted one is written.
TEST_P(StoreGroupCommitTest, AStoreThatDoesNotKeepUpRefusesMoreThan10000QueuedWrites) {
  auto store = OpenStore();
  auto prompt = store->CreatePrompt(Prompt(), kRobot);
  ASSERT_TRUE(prompt.ok()) << prompt.status().ToString();
  const int64_t id = prompt->id;
  auto raw = HoldTheWriteLock();
  std::atomic<int> written{0}, called{0};
  auto count = [&](const Status& s) {
    ++called;
    written += s.ok();
  };
  for (int i = 0; i < 10000; ++i) {
    ASSERT_TRUE(store->QueueObservation(Joining(id, float(i)), kRobot, count).ok()) << i;
  }
  const Status refused = store->QueueObservation(Joining(id, -1.0f), kRobot, count);
  EXPECT_EQ(refused.code(), StatusCode::kUnavailable) << refused.ToString();
  EXPECT_NE(refused.message().find("send the frame again later"), std::string::npos);
  raw->Exec("COMMIT");
  store.reset();  // writes what is queued
  EXPECT_EQ(called, 10000);
  EXPECT_EQ(written, 10000);
  EXPECT_EQ(Raw()->Text("SELECT count(*) FROM observations"), "10000");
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
