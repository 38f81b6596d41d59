#include "tests/ontology/store_backends.h"

#include <libpq-fe.h>
#include <stdlib.h>
#include <unistd.h>

#include <fstream>
#include <optional>

#include "ontology/postgres/postgres_store.h"
#include "ontology/sqlite_store.h"
#include "tests/ontology/postgres_cluster.h"
#include "tests/ontology/raw_db.h"

namespace kenning::ontology {
namespace {

// The cluster this process's tests share: the one the ctest fixture started
// (tests/CMakeLists.txt: postgres_test_cluster writes its folder into
// $KENNING_BINARY_DIR/postgres-test-cluster), else one started on first use
// and stopped when the tests end.
struct SharedCluster {
  bool tried = false;
  bool owned = false;
  std::optional<PostgresCluster> cluster;
  std::string missing;  // why there is no cluster
};

SharedCluster& Shared() {
  static SharedCluster shared;
  return shared;
}

const PostgresCluster* Cluster(std::string* why) {
  SharedCluster& s = Shared();
  if (!s.tried) {
    s.tried = true;
    if (const char* binary_dir = std::getenv("KENNING_BINARY_DIR")) {
      std::ifstream named(std::filesystem::path(binary_dir) / "postgres-test-cluster");
      std::string dir;
      if (std::getline(named, dir)) {
        auto attached = PostgresCluster::Attach(dir);
        if (attached.ok()) s.cluster.emplace(*std::move(attached));
      }
    }
    if (!s.cluster) {
      std::string pattern = (std::filesystem::temp_directory_path() / "kenning-pg-XXXXXX").string();
      auto started = mkdtemp(pattern.data()) != nullptr
                         ? PostgresCluster::Start(pattern)
                         : StatusOr<PostgresCluster>(InternalError("mkdtemp failed"));
      if (started.ok()) {
        s.cluster.emplace(*std::move(started));
        s.owned = true;
      } else {
        std::error_code ignored;
        std::filesystem::remove_all(pattern, ignored);
        s.missing = started.status().ToString();
      }
    }
  }
  *why = s.missing;
  return s.cluster ? &*s.cluster : nullptr;
}

class StopSharedCluster : public ::testing::Environment {
 public:
  void TearDown() override {
    SharedCluster& s = Shared();
    if (s.owned) {
      Status stopped = s.cluster->Stop();
      EXPECT_TRUE(stopped.ok()) << stopped.ToString();
      s.cluster.reset();
      s.owned = false;
    }
  }
};

[[maybe_unused]] ::testing::Environment* const kStopSharedCluster =
    ::testing::AddGlobalTestEnvironment(new StopSharedCluster);

class SqliteRaw final : public RawSql {
 public:
  explicit SqliteRaw(const std::filesystem::path& file) : db_(file) {}
  void Exec(const std::string& sql) override { db_.Exec(sql); }
  bool Fails(const std::string& sql) override { return db_.TryExec(sql) != SQLITE_OK; }
  std::string Text(const std::string& sql) override { return db_.Text(sql); }
  std::string Bytes(const std::string& hex) override { return "x'" + hex + "'"; }
  void AllowAuditTampering() override {
    db_.Exec("DROP TRIGGER audit_log_no_update; DROP TRIGGER audit_log_no_delete;");
  }

 private:
  RawDb db_;
};

class PostgresRaw final : public RawSql {
 public:
  explicit PostgresRaw(const std::string& uri) : conn_(PQconnectdb(uri.c_str())) {
    EXPECT_EQ(PQstatus(conn_), CONNECTION_OK) << PQerrorMessage(conn_);
  }
  ~PostgresRaw() override { PQfinish(conn_); }
  void Exec(const std::string& sql) override {
    PGresult* result = PQexec(conn_, sql.c_str());
    EXPECT_TRUE(Succeeded(result)) << PQresultErrorMessage(result) << " in " << sql;
    PQclear(result);
  }
  bool Fails(const std::string& sql) override {
    PGresult* result = PQexec(conn_, sql.c_str());
    const bool failed = !Succeeded(result);
    PQclear(result);
    return failed;
  }
  std::string Text(const std::string& sql) override {
    PGresult* result = PQexec(conn_, sql.c_str());
    EXPECT_TRUE(Succeeded(result)) << PQresultErrorMessage(result) << " in " << sql;
    std::string out;
    if (PQresultStatus(result) == PGRES_TUPLES_OK && PQntuples(result) > 0 &&
        !PQgetisnull(result, 0, 0)) {
      out = PQgetvalue(result, 0, 0);
    }
    PQclear(result);
    return out;
  }
  std::string Bytes(const std::string& hex) override { return "'\\x" + hex + "'"; }
  void AllowAuditTampering() override {
    Exec("ALTER TABLE audit_log DISABLE TRIGGER USER; ALTER TABLE audit_head DISABLE TRIGGER USER");
  }

 private:
  static bool Succeeded(const PGresult* result) {
    return PQresultStatus(result) == PGRES_COMMAND_OK || PQresultStatus(result) == PGRES_TUPLES_OK;
  }
  PGconn* conn_;
};

}  // namespace

std::string BackendName(const ::testing::TestParamInfo<Backend>& info) {
  return info.param == Backend::kSqlite ? "Sqlite" : "Postgres";
}

void StoreTest::SetUp() {
  if (backend() != Backend::kPostgres) return;
  std::string why;
  if (Cluster(&why) == nullptr) GTEST_SKIP() << "no PostgreSQL for the tests: " << why;
  MakeDatabase(place_);
}

void StoreTest::MakeDatabase(Place& place) {
  std::string why;
  const PostgresCluster* cluster = Cluster(&why);
  ASSERT_NE(cluster, nullptr) << why;
  static int databases = 0;
  place.database = "kenning_test_" + std::to_string(getpid()) + "_" + std::to_string(++databases);
  Status created = cluster->CreateDatabase(place.database);
  ASSERT_TRUE(created.ok()) << created.ToString();
  place.uri = cluster->Uri(place.database);
}

void StoreTest::TearDown() {
  std::string why;
  for (const Place* place : {&place_, other_.get()}) {
    if (place == nullptr || place->database.empty()) continue;
    Status dropped = Cluster(&why)->DropDatabase(place->database);
    EXPECT_TRUE(dropped.ok()) << dropped.ToString();
  }
}

std::string StoreTest::location() const {
  return backend() == Backend::kSqlite ? (place_.dir.path() / "kenning.db").string() : place_.uri;
}

StatusOr<std::unique_ptr<Store>> StoreTest::TryOpen(const Place& place, Clock clock) {
  if (backend() == Backend::kSqlite) {
    SqliteStoreOptions options;
    options.clock = std::move(clock);
    KENNING_ASSIGN_OR_RETURN(auto store, SqliteStore::OpenDataDir(place.dir.path(), options));
    return std::unique_ptr<Store>(std::move(store));
  }
  PostgresStoreOptions options;
  options.clock = std::move(clock);
  KENNING_ASSIGN_OR_RETURN(auto store, PostgresStore::Open(place.uri, options));
  return std::unique_ptr<Store>(std::move(store));
}

StatusOr<std::unique_ptr<Store>> StoreTest::TryOpenStore(Clock clock) {
  return TryOpen(place_, std::move(clock));
}

std::unique_ptr<Store> StoreTest::OpenStore(Clock clock) {
  auto store = TryOpenStore(std::move(clock));
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  return store.ok() ? *std::move(store) : nullptr;
}

std::unique_ptr<Store> StoreTest::OpenOtherStore() {
  if (other_ == nullptr) {
    other_ = std::make_unique<Place>();
    if (backend() == Backend::kPostgres) MakeDatabase(*other_);
  }
  auto store = TryOpen(*other_, NowUnixMillis);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  return store.ok() ? *std::move(store) : nullptr;
}

std::unique_ptr<RawSql> StoreTest::Raw() {
  if (backend() == Backend::kSqlite) return std::make_unique<SqliteRaw>(location());
  return std::make_unique<PostgresRaw>(place_.uri);
}

}  // namespace kenning::ontology
