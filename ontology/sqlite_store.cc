#include "ontology/sqlite_store.h"

#include <bit>
#include <system_error>

#include "ontology/audit_chain.h"
#include "ontology/json_mapping.h"
#include "ontology/sqlite_schema.h"

namespace kenning::ontology {

static_assert(std::endian::native == std::endian::little,
              "embedding BLOBs are stored as little-endian float32");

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
  KENNING_RETURN_IF_ERROR(writer->Exec("PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON"));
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
    : path_(std::move(path)), options_(std::move(options)), writer_(std::move(writer)) {}

SqliteStore::~SqliteStore() = default;

std::string SqliteStore::Now() const { return FormatUtcMillis(options_.clock()); }

Status SqliteStore::Write(const Body& body, const AuditEntry* failure) {
  Status status;
  {
    std::lock_guard<std::mutex> lock(writer_mutex_);
    status = writer_->Exec("BEGIN IMMEDIATE");
    if (status.ok()) {
      status = body(*writer_);
      if (status.ok()) status = writer_->Exec("COMMIT");
      if (!status.ok()) (void)writer_->Exec("ROLLBACK");
    }
  }
  if (!status.ok() && failure != nullptr && status.code() == StatusCode::kConflict) {
    AuditEntry entry = *failure;
    entry.outcome = std::string(StatusCodeName(status.code()));
    entry.details_json = DumpJson({{"error", status.message()}});
    // Best effort: the caller gets the original conflict either way.
    (void)Write([&](SqliteConnection& db) { return AppendAuditIn(db, entry).status(); });
  }
  return status;
}

Status SqliteStore::Read(const Body& body) {
  std::unique_ptr<SqliteConnection> db;
  {
    std::lock_guard<std::mutex> lock(readers_mutex_);
    if (!idle_readers_.empty()) {
      db = std::move(idle_readers_.back());
      idle_readers_.pop_back();
    }
  }
  if (db == nullptr) {
    KENNING_ASSIGN_OR_RETURN(
        db, SqliteConnection::Open(path_, true, options_.busy_timeout_ms, options_.vfs));
  }
  Status status = db->Exec("BEGIN");
  if (status.ok()) {
    status = body(*db);
    Status end = db->Exec(status.ok() ? "COMMIT" : "ROLLBACK");
    if (status.ok()) status = end;
  }
  std::lock_guard<std::mutex> lock(readers_mutex_);
  if (idle_readers_.size() < options_.max_idle_readers) idle_readers_.push_back(std::move(db));
  return status;
}

StatusOr<int64_t> SqliteStore::AppendAuditIn(SqliteConnection& db, const AuditEntry& entry) {
  AuditRecord row;
  {
    KENNING_ASSIGN_OR_RETURN(auto head,
                             db.PrepareCached("SELECT rows, hash FROM audit_head WHERE id = 1"));
    KENNING_ASSIGN_OR_RETURN(bool found, head.Step());
    if (!found) return DataLossError("the audit head is missing; run 'kenning audit verify'");
    row.seq = head.Int(0) + 1;
    row.prev_hash = head.Text(1);
  }
  row.time = entry.time.empty() ? Now() : entry.time;
  row.actor = entry.actor;
  row.role = entry.role;
  row.action = entry.action;
  row.entity = entry.entity;
  row.entity_id = entry.entity_id;
  row.outcome = entry.outcome;
  row.details_json = entry.details_json;
  row.hash = AuditRowHash(row.prev_hash, row);
  KENNING_ASSIGN_OR_RETURN(
      auto insert,
      db.PrepareCached(
          "INSERT INTO audit_log (seq, time, actor, role, action, entity, entity_id, "
          "outcome, details, prev_hash, hash) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"));
  insert.BindAll(row.seq, row.time, row.actor, row.role, row.action, row.entity, row.entity_id,
                 row.outcome, row.details_json, row.prev_hash, row.hash);
  KENNING_RETURN_IF_ERROR(insert.Run());
  KENNING_ASSIGN_OR_RETURN(
      auto update, db.PrepareCached("UPDATE audit_head SET rows = ?, hash = ? WHERE id = 1"));
  update.BindAll(row.seq, row.hash);
  KENNING_RETURN_IF_ERROR(update.Run());
  return row.seq;
}

}  // namespace kenning::ontology
