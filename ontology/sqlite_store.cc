#include "ontology/sqlite_store.h"

#include <system_error>

#include "ontology/sqlite_schema.h"

namespace kenning::ontology {
namespace {

// The shared SQL (ontology/sql_store*.cc) on one SQLite connection.
class SqliteCursor final : public SqlCursor {
 public:
  explicit SqliteCursor(SqliteStatement stmt) : stmt_(std::move(stmt)) {}
  void BindInt(int index, int64_t value) override { stmt_.BindInt(index, value); }
  void BindDouble(int index, double value) override { stmt_.BindDouble(index, value); }
  void BindText(int index, std::string_view value) override { stmt_.BindText(index, value); }
  void BindBlob(int index, BlobRef blob) override { stmt_.BindBlob(index, blob); }
  void BindNull(int index) override { stmt_.BindNull(index); }
  StatusOr<bool> Step() override { return stmt_.Step(); }
  bool IsNull(int column) const override { return stmt_.IsNull(column); }
  int64_t Int(int column) const override { return stmt_.Int(column); }
  double Double(int column) const override { return stmt_.Double(column); }
  std::string Text(int column) const override { return stmt_.Text(column); }
  std::string Blob(int column) const override { return stmt_.Blob(column); }

 private:
  SqliteStatement stmt_;
};

class SqliteSql final : public SqlConnection {
 public:
  explicit SqliteSql(SqliteConnection& db) : db_(db) {}
  Status Exec(std::string_view sql) override { return db_.Exec(sql); }
  StatusOr<SqlQuery> Prepare(std::string_view sql) override {
    KENNING_ASSIGN_OR_RETURN(SqliteStatement stmt, db_.Prepare(sql));
    return SqlQuery(std::make_unique<SqliteCursor>(std::move(stmt)));
  }
  StatusOr<SqlQuery> PrepareCached(std::string_view sql) override {
    KENNING_ASSIGN_OR_RETURN(SqliteStatement stmt, db_.PrepareCached(sql));
    return SqlQuery(std::make_unique<SqliteCursor>(std::move(stmt)));
  }
  int64_t Changes() const override { return db_.Changes(); }
  // A rowid table picks max(rowid) + 1, past any id given.
  Status IdsWereGiven(std::string_view) override { return Status::Ok(); }

 private:
  SqliteConnection& db_;
};

}  // namespace

StatusOr<std::unique_ptr<SqliteStore>> SqliteStore::Open(const std::filesystem::path& file,
                                                         SqliteStoreOptions options) {
  KENNING_ASSIGN_OR_RETURN(
      auto writer, SqliteConnection::Open(file, false, options.busy_timeout_ms, options.vfs));
  {
    KENNING_ASSIGN_OR_RETURN(auto stmt, writer->Prepare("PRAGMA journal_mode = WAL"));
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row || stmt.Text(0) != "wal") {
      return FailedPreconditionError("cannot put '" + file.string() +
                                     "' in WAL mode; is it on a network file system?");
    }
  }
  // A group of writes keeps each write's savepoint journal in memory: on
  // disk it cost a temporary file's writes for every write in the group.
  KENNING_RETURN_IF_ERROR(writer->Exec(
      "PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON; PRAGMA temp_store = MEMORY"));
  KENNING_RETURN_IF_ERROR(MigrateSchema(*writer).WithContext(file.string()));
  return std::unique_ptr<SqliteStore>(new SqliteStore(file, std::move(options), std::move(writer)));
}

StatusOr<std::unique_ptr<SqliteStore>> SqliteStore::OpenDataDir(const std::filesystem::path& dir,
                                                                SqliteStoreOptions options) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    return FailedPreconditionError("cannot create the data folder '" + dir.string() +
                                   "': " + error.message());
  }
  return Open(dir / "kenning.db", std::move(options));
}

StatusOr<std::unique_ptr<SqliteStore>> SqliteStore::OpenExistingDataDir(
    const std::filesystem::path& dir, SqliteStoreOptions options) {
  std::filesystem::path file = dir / "kenning.db";
  if (!std::filesystem::exists(file)) {
    return NotFoundError("no kenning database at '" + file.string() +
                         "'; check --data or create one (e.g. 'kenning token create')");
  }
  return Open(file, std::move(options));
}

SqliteStore::SqliteStore(std::filesystem::path path, SqliteStoreOptions options,
                         std::unique_ptr<SqliteConnection> writer)
    : SqlStore(options.clock),
      path_(std::move(path)),
      options_(std::move(options)),
      writer_(std::move(writer)),
      readers_(options_.max_idle_readers) {}

SqliteStore::~SqliteStore() { StopQueuedWrites(); }

Status SqliteStore::WriteTransaction(const Body& body) {
  std::lock_guard<std::mutex> lock(writer_mutex_);
  SqliteSql db(*writer_);
  Status status = writer_->Exec("BEGIN IMMEDIATE");
  if (status.ok()) {
    status = body(db);
    if (status.ok()) status = writer_->Exec("COMMIT");
    if (!status.ok()) (void)writer_->Exec("ROLLBACK");
  }
  return status;
}

Status SqliteStore::ReadTransaction(const Body& body) {
  std::unique_ptr<SqliteConnection> reader = readers_.Take();
  if (reader == nullptr) {
    KENNING_ASSIGN_OR_RETURN(
        reader, SqliteConnection::Open(path_, true, options_.busy_timeout_ms, options_.vfs));
  }
  Status status = reader->Exec("BEGIN");
  if (status.ok()) {
    SqliteSql db(*reader);
    status = body(db);
    Status end = reader->Exec(status.ok() ? "COMMIT" : "ROLLBACK");
    if (status.ok()) status = end;
  }
  readers_.Give(std::move(reader));
  return status;
}

}  // namespace kenning::ontology
