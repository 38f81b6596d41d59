// What is PostgreSQL's own: its schema versions, connection faults, the
// database refusing a fork of the audit chain, text it cannot hold.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "ontology/postgres/postgres_connection.h"
#include "ontology/postgres/postgres_schema.h"
#include "ontology/postgres/postgres_store.h"
#include "tests/ontology/store_backends.h"

namespace kenning::ontology {
namespace {

class PostgresStoreTest : public StoreTest {};

TEST_P(PostgresStoreTest, MigratesAnEmptyDatabaseOnceAndRecordsTheVersion) {
  ASSERT_NE(OpenStore(), nullptr);
  auto raw = Raw();
  EXPECT_EQ(raw->Text("SELECT version FROM schema_version"), "2");
  EXPECT_EQ(raw->Text("SELECT count(*) FROM skills"), "1");
  EXPECT_EQ(raw->Text("SELECT name FROM skills"), "default");
  // Version 2: the trigger that tells other replicas about a write.
  EXPECT_EQ(raw->Text("SELECT count(*) FROM pg_trigger WHERE tgname = 'audit_log_changed'"), "1");
  EXPECT_EQ(raw->Text("SELECT rows FROM audit_head"), "0");
  ASSERT_NE(OpenStore(), nullptr);  // nothing to do the second time
  EXPECT_EQ(raw->Text("SELECT version FROM schema_version"), "2");
  EXPECT_EQ(raw->Text("SELECT count(*) FROM skills"), "1");
  EXPECT_EQ(PostgresSchemaMigrations().size(), static_cast<size_t>(kPostgresSchemaVersion));
}

TEST_P(PostgresStoreTest, ReplicasStartingTogetherMigrateOnce) {
  std::vector<Status> opened(4);
  std::vector<std::thread> replicas;
  for (Status& status : opened) {
    replicas.emplace_back([&] { status = TryOpenStore().status(); });
  }
  for (std::thread& r : replicas) r.join();
  for (const Status& status : opened) EXPECT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(Raw()->Text("SELECT count(*) FROM skills"), "1");
  EXPECT_EQ(Raw()->Text("SELECT version FROM schema_version"), "2");
}

TEST_P(PostgresStoreTest, RefusesADatabaseNewerThanThisKenning) {
  ASSERT_NE(OpenStore(), nullptr);
  Raw()->Exec("UPDATE schema_version SET version = 7");
  auto store = TryOpenStore();
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("schema version 7"), std::string::npos)
      << store.status().ToString();
  EXPECT_NE(store.status().message().find("upgrade kenning"), std::string::npos);
}

TEST_P(PostgresStoreTest, AServerThatIsNotThereIsAClearError) {
  auto store = PostgresStore::Open("postgresql://kenning@/kenning?host=/nonexistent&port=5432");
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("cannot connect to PostgreSQL"), std::string::npos)
      << store.status().ToString();
  EXPECT_NE(store.status().message().find("check that the server runs"), std::string::npos)
      << store.status().ToString();

  std::string uri = location();
  uri.replace(uri.find("kenning_test_"), std::string("kenning_test_").size(), "missing_");
  auto missing = PostgresStore::Open(uri);
  EXPECT_EQ(missing.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(missing.status().message().find("does not exist"), std::string::npos)
      << missing.status().ToString();
  EXPECT_NE(missing.status().message().find("createdb"), std::string::npos);
}

// The server ends every connection of the store (as a restart or a failover
// would): the call that meets a dead connection is Unavailable and says to
// retry; the next call reconnects, and nothing acknowledged was lost.
TEST_P(PostgresStoreTest, ALostConnectionIsUnavailableAndTheNextCallReconnects) {
  auto store = OpenStore();
  ASSERT_TRUE(store->AppendAudit({"robot-1", "robot", "assess", "robot", "r1"}).ok());
  ASSERT_TRUE(store->VerifyAudit().ok());  // a pooled reader now exists
  Raw()->Exec(
      "SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE datname = "
      "current_database() AND pid <> pg_backend_pid()");
  auto write = store->AppendAudit({"robot-1", "robot", "assess", "robot", "r2"});
  EXPECT_EQ(write.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(write.status().message().find("retry"), std::string::npos) << write.status().ToString();
  auto read = store->VerifyAudit();
  EXPECT_EQ(read.status().code(), StatusCode::kUnavailable) << read.status().ToString();

  auto retried = store->AppendAudit({"robot-1", "robot", "assess", "robot", "r2"});
  ASSERT_TRUE(retried.ok()) << retried.status().ToString();
  EXPECT_EQ(*retried, 2);
  auto verified = store->VerifyAudit();
  ASSERT_TRUE(verified.ok()) << verified.status().ToString();
  EXPECT_TRUE(verified->ok);
  EXPECT_EQ(verified->rows, 2);
}

// Another client (a replica, or psql) holds the writers' lock: writes wait
// for it up to the lock timeout and are then Unavailable, saying to retry;
// reads do not wait at all.
TEST_P(PostgresStoreTest, AWriterHeldUpPastTheLockTimeoutIsUnavailableAndReadersGoOn) {
  auto store = PostgresStore::Open(location(), {.lock_timeout_ms = 200});
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  ASSERT_TRUE((*store)->AppendAudit({"robot-1", "robot", "assess", "robot", "r1"}).ok());
  auto holder = Raw();
  holder->Exec("BEGIN; SELECT rows FROM audit_head WHERE id = 1 FOR UPDATE");
  auto write = (*store)->AppendAudit({"robot-1", "robot", "assess", "robot", "r2"});
  EXPECT_EQ(write.status().code(), StatusCode::kUnavailable) << write.status().ToString();
  EXPECT_NE(write.status().message().find("busy, retry"), std::string::npos)
      << write.status().ToString();
  auto read = (*store)->VerifyAudit();
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(read->rows, 1);
  holder->Exec("COMMIT");
  auto retried = (*store)->AppendAudit({"robot-1", "robot", "assess", "robot", "r2"});
  ASSERT_TRUE(retried.ok()) << retried.status().ToString();
  EXPECT_EQ(*retried, 2);
}

// Even a writer that skips the head lock cannot fork the chain: a second row
// after the same head repeats its prev_hash, which the schema refuses.
TEST_P(PostgresStoreTest, TheDatabaseRefusesASecondRowAfterOneHead) {
  auto store = OpenStore();
  ASSERT_TRUE(
      store->AppendAudits(std::vector<AuditEntry>(2, {"a", "robot", "assess", "x", ""})).ok());
  auto raw = Raw();
  EXPECT_TRUE(raw->Fails(
      "INSERT INTO audit_log (seq, time, actor, role, action, entity, entity_id, outcome, "
      "details, prev_hash, hash) SELECT 3, time, actor, role, action, entity, entity_id, "
      "outcome, details, prev_hash, 'fork' FROM audit_log WHERE seq = 2"));
  EXPECT_EQ(raw->Text("SELECT count(*) FROM audit_log"), "2");
}

TEST_P(PostgresStoreTest, TextWithANulIsRefusedNotCut) {
  auto store = OpenStore();
  auto token = store->CreateToken(std::string("robot\0one", 9), Role::kRobot, "", kAlice);
  EXPECT_EQ(token.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(token.status().message().find("NUL"), std::string::npos) << token.status().ToString();
  EXPECT_TRUE(store->ListTokens()->empty());
}

TEST(PostgresPlaceholdersTest, NumbersParametersAsSqliteDoes) {
  EXPECT_EQ(PostgresPlaceholders("SELECT a FROM t WHERE b = ? AND c = ?"),
            "SELECT a FROM t WHERE b = $1 AND c = $2");
  EXPECT_EQ(PostgresPlaceholders("WHERE (?1 = '' OR s = ?1) LIMIT ?4"),
            "WHERE ($1 = '' OR s = $1) LIMIT $4");
  EXPECT_EQ(PostgresPlaceholders("SET a = ?2 WHERE b = ? AND c = ?"),
            "SET a = $2 WHERE b = $3 AND c = $4");
  EXPECT_EQ(PostgresPlaceholders("WHERE a = 'it''s ?' AND \"b?\" = ?"),
            "WHERE a = 'it''s ?' AND \"b?\" = $1");
}

// LISTEN/NOTIFY between two instances: another instance's write wakes the
// signal at its commit, an assessment's audit row does not; a broadcast
// reaches the other signal and not the sender's own; an oversized one is
// refused.
TEST_P(PostgresStoreTest, TheChangeSignalWakesOnWritesAndCarriesMessages) {
  using std::chrono::milliseconds;
  auto a = OpenStore();
  auto b = OpenStore();
  auto listens_a = a->OpenChangeSignal();
  auto listens_b = b->OpenChangeSignal();
  ASSERT_TRUE(listens_a.ok() && listens_b.ok()) << listens_a.status().ToString();
  ChangeSignal& sa = **listens_a;
  ChangeSignal& sb = **listens_b;
  std::vector<std::string> messages;
  EXPECT_FALSE(sa.Wait(milliseconds(100), &messages));

  ASSERT_TRUE(b->AppendAudit({"robot-1", "robot", "assess", "robot", "robot-1"}).ok());
  EXPECT_FALSE(sa.Wait(milliseconds(300), &messages));
  StatementDraft d;
  d.concept_text = "forest";
  ASSERT_TRUE(b->CreateStatement(d, kAlice).ok());
  EXPECT_TRUE(sa.Wait(milliseconds(5000), &messages));
  EXPECT_TRUE(messages.empty());
  EXPECT_FALSE(sa.Wait(milliseconds(100), &messages));  // one commit, one wake-up

  ASSERT_TRUE(sb.Broadcast("hello from b").ok());
  EXPECT_FALSE(sa.Wait(milliseconds(5000), &messages));  // a message, no change
  EXPECT_EQ(messages, std::vector<std::string>{"hello from b"});
  messages.clear();
  EXPECT_TRUE(sb.Wait(milliseconds(5000), &messages));  // the statement's commit
  EXPECT_FALSE(sb.Wait(milliseconds(300), &messages));
  EXPECT_TRUE(messages.empty()) << messages[0];
  EXPECT_EQ(sb.Broadcast(std::string(ChangeSignal::kMaxMessage + 1, 'x')).code(),
            StatusCode::kInvalidArgument);
}

INSTANTIATE_TEST_SUITE_P(Backends, PostgresStoreTest, ::testing::Values(Backend::kPostgres),
                         BackendName);

}  // namespace
}  // namespace kenning::ontology
