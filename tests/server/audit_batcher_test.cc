// The audit batcher over a real store whose disk fills up (FailingVfs): a
// refused group is kept and retried in order, never lost or written twice.
#include "server/audit_batcher.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <thread>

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
  //! entity_id of every stored "assess" row, in seq order.
  std::vector<std::string> StoredRows() {
    std::vector<std::string> ids;
    EXPECT_TRUE(store_
                    ->QueryAudit({.action = "assess"},
                                 [&](const ontology::AuditRecord& r) {
                                   ids.push_back(r.entity_id);
                                   return true;
                                 })
                    .ok());
    auto verified = store_->VerifyAudit();
    EXPECT_TRUE(verified.ok() && verified->ok);
    return ids;
  }
  //! Polls `done` for up to 10 s.
  static bool Eventually(const std::function<bool()>& done) {
    for (auto end = std::chrono::steady_clock::now() + 10s; std::chrono::steady_clock::now() < end;
         std::this_thread::sleep_for(5ms)) {
      if (done()) return true;
    }
    return done();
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

TEST_F(AuditBatcherTest, TimedFlushKeepsRetryingUntilTheDiskIsFreed) {
  AuditBatcher batcher(*store_, 10ms);
  FailingVfs::FailAfter(0, SQLITE_IOERR);
  for (int n = 1; n <= 5; ++n) batcher.Add(Row(n));
  ASSERT_TRUE(Eventually([&] { return batcher.failed_flushes() >= 3; }));
  EXPECT_EQ(batcher.written(), 0u);
  FailingVfs::Heal();
  ASSERT_TRUE(Eventually([&] { return batcher.written() == 5; }));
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

}  // namespace
}  // namespace kenning::server
