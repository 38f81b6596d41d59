// The audit batcher over a real store whose disk fills up (FailingVfs): a
// refused group is kept and retried in order, never lost or written twice;
// rows keep their events' times; a waiter's row is written before it returns.
#include "server/audit_batcher.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <chrono>
#include <set>
#include <thread>

#include "ontology/clock.h"
#include "tests/ontology/temp_dir.h"
#include "tests/server/failing_vfs.h"

namespace kenning::server {
namespace {

using testing::FailingVfs;
using namespace std::chrono_literals;

constexpr auto kNever = std::chrono::hours(1);  // no timed flush during a test

class AuditBatcherTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ontology::SqliteStoreOptions options;
    options.vfs = FailingVfs::Name();
    store_ = ontology::OpenStore(dir_.path(), options);
    ASSERT_NE(store_, nullptr);
  }
  void TearDown() override { FailingVfs::Heal(); }

  static ontology::AuditEntry Row(int n) {
    return {"r1", "robot", "assess", "robot", std::to_string(n), "ok", "{}"};
  }
  //! `field` of every "assess" row in `store`, in seq order; the chain verifies.
  static std::vector<std::string> Stored(ontology::Store& store,
                                         std::string ontology::AuditRecord::*field) {
    std::vector<std::string> values;
    EXPECT_TRUE(store
                    .QueryAudit({.action = "assess"},
                                [&](const ontology::AuditRecord& r) {
                                  values.push_back(r.*field);
                                  return true;
                                })
                    .ok());
    auto verified = store.VerifyAudit();
    EXPECT_TRUE(verified.ok() && verified->ok);
    return values;
  }
  //! entity_id of every stored "assess" row, in seq order.
  std::vector<std::string> StoredRows() {
    return Stored(*store_, &ontology::AuditRecord::entity_id);
  }
  ontology::TempDir dir_;
  std::unique_ptr<ontology::SqliteStore> store_;
};

TEST_F(AuditBatcherTest, RefusedGroupIsRetriedInOrderOnTheNextFlush) {
  AuditBatcher batcher(*store_, kNever);
  batcher.Add(Row(1));
  batcher.Add(Row(2));
  FailingVfs::FailAfter(0, SQLITE_FULL);
  Status refused = batcher.Flush();
  EXPECT_EQ(refused.code(), StatusCode::kUnavailable) << refused.ToString();
  batcher.Add(Row(3));
  EXPECT_FALSE(batcher.Flush().ok());
  EXPECT_EQ(batcher.failed_flushes(), 2u);
  EXPECT_EQ(batcher.pending(), 3u);
  EXPECT_EQ(batcher.written(), 0u);

  FailingVfs::Heal();
  EXPECT_TRUE(batcher.Flush().ok());
  EXPECT_EQ(batcher.written(), 3u);
  EXPECT_EQ(batcher.pending(), 0u);
  EXPECT_EQ(batcher.dropped(), 0u);
  EXPECT_EQ(StoredRows(), (std::vector<std::string>{"1", "2", "3"}));
  const std::string metrics = batcher.RenderMetrics();
  EXPECT_NE(metrics.find("kenning_audit_flush_failures_total 2\n"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("kenning_audit_rows_written_total 3\n"), std::string::npos) << metrics;
}

// The flusher's own retries, one every interval while the disk refuses:
// each wait returns with the error of one more refused write, and the first
// wait after the disk is freed with every row written, once and in order.
TEST_F(AuditBatcherTest, TimedFlushKeepsRetryingUntilTheDiskIsFreed) {
  AuditBatcher batcher(*store_, 10ms);
  FailingVfs::FailAfter(0, SQLITE_IOERR);
  std::vector<AuditBatcher::Ticket> tickets;
  for (int n = 1; n <= 5; ++n) tickets.push_back(batcher.Add(Row(n)));
  for (int attempt = 1; attempt <= 3; ++attempt) {
    EXPECT_EQ(batcher.WaitWritten(tickets).code(), StatusCode::kUnavailable) << attempt;
  }
  EXPECT_GE(batcher.failed_flushes(), 3u);
  EXPECT_EQ(batcher.written(), 0u);
  FailingVfs::Heal();
  ASSERT_TRUE(batcher.WaitWritten(tickets).ok());
  EXPECT_EQ(batcher.written(), 5u);
  EXPECT_EQ(StoredRows(), (std::vector<std::string>{"1", "2", "3", "4", "5"}));
}

TEST_F(AuditBatcherTest, FailureMidTransactionWritesNothingOfTheGroup) {
  AuditBatcher batcher(*store_, kNever);
  for (int n = 1; n <= 300; ++n) batcher.Add(Row(n));
  // A few pages in: part of the group reached the log, none of it counts.
  FailingVfs::FailAfter(3, SQLITE_FULL);
  ASSERT_FALSE(batcher.Flush().ok());
  FailingVfs::Heal();
  EXPECT_EQ(StoredRows().size(), 0u);
  ASSERT_TRUE(batcher.Flush().ok());
  std::vector<std::string> rows = StoredRows();
  ASSERT_EQ(rows.size(), 300u);
  EXPECT_EQ(rows.front(), "1");
  EXPECT_EQ(rows.back(), "300");
}

TEST_F(AuditBatcherTest, PastTheLimitTheOldestRowsAreDroppedAndCounted) {
  AuditBatcher batcher(*store_, kNever, 512, /*max_pending=*/3);
  FailingVfs::FailAfter(0, SQLITE_FULL);
  for (int n = 1; n <= 2; ++n) batcher.Add(Row(n));
  EXPECT_FALSE(batcher.Flush().ok());
  for (int n = 3; n <= 5; ++n) batcher.Add(Row(n));
  EXPECT_EQ(batcher.dropped(), 2u);
  EXPECT_EQ(batcher.pending(), 3u);
  FailingVfs::Heal();
  ASSERT_TRUE(batcher.Flush().ok());
  EXPECT_EQ(StoredRows(), (std::vector<std::string>{"3", "4", "5"}));
}

// Each row carries the time it was added at, not the time of the write: the
// store's clock says an hour later when the group is written.
TEST_F(AuditBatcherTest, RowsCarryTheTimeTheyWereAddedAt) {
  int64_t now = *ontology::ParseUtcMillis("2024-06-01T08:00:00.250Z");
  ontology::TempDir dir;
  auto store = ontology::OpenStore(
      dir.path(), {.clock = [&] { return now + 3600 * 1000; }, .vfs = FailingVfs::Name()});
  ASSERT_NE(store, nullptr);
  AuditBatcher batcher(*store, kNever, 512, 200000, [&] { return now; });
  batcher.Add(Row(1));
  now += 1500;
  ontology::AuditEntry given = Row(2);
  given.time = "2024-05-31T23:59:59.999Z";  // an event's own time is kept
  batcher.Add(given);
  now += 60 * 1000;
  ASSERT_TRUE(batcher.Flush().ok());
  EXPECT_EQ(Stored(*store, &ontology::AuditRecord::time),
            (std::vector<std::string>{"2024-06-01T08:00:00.250Z", "2024-05-31T23:59:59.999Z"}));
  // The store refuses a time in another form.
  ontology::AuditEntry odd = Row(3);
  odd.time = "2024-06-01 08:00";
  EXPECT_EQ(store->AppendAudit(odd).status().code(), StatusCode::kInvalidArgument);
}

// A caller that waits for its row finds it in the store when the wait
// returns, although no timed write would come for an hour (a group commit).
TEST_F(AuditBatcherTest, AWaitedRowIsInTheStoreWhenTheWaitReturns) {
  AuditBatcher batcher(*store_, kNever);
  batcher.Add(Row(1));  // nobody waits for it: it goes with the next group
  const AuditBatcher::Ticket second = batcher.Add(Row(2));
  ASSERT_TRUE(batcher.WaitWritten({second}).ok());
  EXPECT_EQ(StoredRows(), (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(batcher.pending(), 0u);
  EXPECT_TRUE(batcher.WaitWritten({second}).ok());  // written already
  EXPECT_EQ(batcher.WaitWritten({99}).code(), StatusCode::kInvalidArgument);
}

TEST_F(AuditBatcherTest, ConcurrentWaitersAllFindTheirRows) {
  AuditBatcher batcher(*store_, kNever);
  std::vector<std::thread> threads;
  std::atomic<int> refused{0};
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 10; ++i) {
        if (!batcher.WaitWritten({batcher.Add(Row(t * 100 + i))}).ok()) ++refused;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(refused.load(), 0);
  EXPECT_EQ(batcher.written(), 80u);
  std::vector<std::string> rows = StoredRows();
  EXPECT_EQ(rows.size(), 80u);
  EXPECT_EQ(std::set<std::string>(rows.begin(), rows.end()).size(), 80u);
}

// On a full disk the waiter hears of it, and the row is kept, then written
// once the disk is freed.
TEST_F(AuditBatcherTest, AWaiterGetsTheStoreErrorAndTheRowIsKept) {
  AuditBatcher batcher(*store_, kNever);
  FailingVfs::FailAfter(0, SQLITE_FULL);
  const AuditBatcher::Ticket ticket = batcher.Add(Row(1));
  Status refused = batcher.WaitWritten({ticket});
  EXPECT_EQ(refused.code(), StatusCode::kUnavailable) << refused.ToString();
  EXPECT_NE(refused.message().find("not written yet"), std::string::npos) << refused.ToString();
  EXPECT_EQ(batcher.pending(), 1u);
  FailingVfs::Heal();
  ASSERT_TRUE(batcher.Flush().ok());
  EXPECT_TRUE(batcher.WaitWritten({ticket}).ok());
  EXPECT_EQ(StoredRows(), (std::vector<std::string>{"1"}));
}

}  // namespace
}  // namespace kenning::server
