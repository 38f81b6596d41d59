#include "ontology/sqlite_connection.h"

#include <sqlite3.h>

namespace kenning::ontology {

Status SqliteError(sqlite3* db, int rc, std::string_view what) {
  std::string message =
      std::string(what) + ": " + (db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
  switch (rc & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED: return UnavailableError(message + "; the database is busy, retry");
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return DataLossError(message + "; the database file is damaged, restore a backup");
    case SQLITE_CONSTRAINT: return ConflictError(message);
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
    case SQLITE_READONLY:
      return FailedPreconditionError(message + "; check the path and its permissions");
    // A service answer, not the request's fault: the transaction was rolled
    // back, and the same request succeeds once the disk is fixed.
    case SQLITE_FULL:
      return UnavailableError(message +
                              "; the disk holding the store is full, so nothing was saved: free "
                              "space on it, then retry");
    case SQLITE_IOERR:
      return UnavailableError(message +
                              "; the disk holding the store failed to write, so nothing was "
                              "saved: check the disk and its free space, then retry");
    default: return InternalError(message);
  }
}

SqliteStatement::~SqliteStatement() {
  if (stmt_ == nullptr) return;
  if (lent_ == nullptr) {
    sqlite3_finalize(stmt_);
    return;
  }
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  *lent_ = false;
}

SqliteStatement::SqliteStatement(SqliteStatement&& other) noexcept
    : db_(other.db_),
      stmt_(other.stmt_),
      lent_(other.lent_),
      bind_error_(std::move(other.bind_error_)) {
  other.stmt_ = nullptr;
  other.lent_ = nullptr;
}

namespace {
void Check(sqlite3* db, int rc, Status* error) {
  if (rc != SQLITE_OK && error->ok()) *error = SqliteError(db, rc, "binding a parameter");
}
}  // namespace

SqliteStatement& SqliteStatement::BindInt(int index, int64_t value) {
  Check(db_, sqlite3_bind_int64(stmt_, index, value), &bind_error_);
  return *this;
}

SqliteStatement& SqliteStatement::BindDouble(int index, double value) {
  Check(db_, sqlite3_bind_double(stmt_, index, value), &bind_error_);
  return *this;
}

SqliteStatement& SqliteStatement::BindText(int index, std::string_view value) {
  // A null data pointer would bind SQL NULL; an empty view is the empty string.
  const char* data = value.data() == nullptr ? "" : value.data();
  Check(db_, sqlite3_bind_text64(stmt_, index, data, value.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
        &bind_error_);
  return *this;
}

SqliteStatement& SqliteStatement::BindBlob(int index, BlobRef blob) {
  static const char kEmpty = 0;
  Check(db_,
        sqlite3_bind_blob64(stmt_, index, blob.size == 0 ? &kEmpty : blob.data, blob.size,
                            SQLITE_TRANSIENT),
        &bind_error_);
  return *this;
}

SqliteStatement& SqliteStatement::BindNull(int index) {
  Check(db_, sqlite3_bind_null(stmt_, index), &bind_error_);
  return *this;
}

StatusOr<bool> SqliteStatement::Step() {
  if (!bind_error_.ok()) return bind_error_;
  int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return SqliteError(db_, rc, "running '" + std::string(sqlite3_sql(stmt_)).substr(0, 60) + "'");
}

Status SqliteStatement::Run() {
  while (true) {
    KENNING_ASSIGN_OR_RETURN(bool row, Step());
    if (!row) return Status::Ok();
  }
}

bool SqliteStatement::IsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

int64_t SqliteStatement::Int(int column) const { return sqlite3_column_int64(stmt_, column); }

double SqliteStatement::Double(int column) const { return sqlite3_column_double(stmt_, column); }

std::string SqliteStatement::Text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  if (text == nullptr) return "";
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<size_t>(sqlite3_column_bytes(stmt_, column)));
}

std::string SqliteStatement::Blob(int column) const {
  const void* data = sqlite3_column_blob(stmt_, column);
  int size = sqlite3_column_bytes(stmt_, column);
  if (data == nullptr || size <= 0) return "";
  return std::string(static_cast<const char*>(data), static_cast<size_t>(size));
}

StatusOr<std::unique_ptr<SqliteConnection>> SqliteConnection::Open(
    const std::filesystem::path& path, bool read_only, int busy_timeout_ms,
    const std::string& vfs) {
  sqlite3* db = nullptr;
  int flags = SQLITE_OPEN_NOMUTEX |
              (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  int rc = sqlite3_open_v2(path.c_str(), &db, flags, vfs.empty() ? nullptr : vfs.c_str());
  if (rc != SQLITE_OK) {
    Status status = SqliteError(db, rc, "opening database '" + path.string() + "'");
    sqlite3_close(db);
    return status;
  }
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, busy_timeout_ms);
  return std::unique_ptr<SqliteConnection>(new SqliteConnection(db));
}

SqliteConnection::~SqliteConnection() {
  for (auto& [sql, cached] : cache_) sqlite3_finalize(cached.stmt);
  sqlite3_close(db_);
}

Status SqliteConnection::Exec(std::string_view sql) {
  std::string text(sql);
  char* error = nullptr;
  int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error);
  if (error != nullptr) sqlite3_free(error);
  if (rc != SQLITE_OK) return SqliteError(db_, rc, "running '" + text.substr(0, 60) + "'");
  return Status::Ok();
}

StatusOr<sqlite3_stmt*> SqliteConnection::Compile(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  int rc = sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr);
  if (rc != SQLITE_OK) {
    return SqliteError(db_, rc, "preparing '" + std::string(sql.substr(0, 60)) + "'");
  }
  return stmt;
}

StatusOr<SqliteStatement> SqliteConnection::Prepare(std::string_view sql) {
  KENNING_ASSIGN_OR_RETURN(sqlite3_stmt * stmt, Compile(sql));
  return SqliteStatement(db_, stmt);
}

StatusOr<SqliteStatement> SqliteConnection::PrepareCached(std::string_view sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end()) {
    KENNING_ASSIGN_OR_RETURN(sqlite3_stmt * stmt, Compile(sql));
    it = cache_.emplace(std::string(sql), Cached{stmt, false}).first;
  } else if (it->second.lent) {
    return Prepare(sql);
  }
  it->second.lent = true;
  return SqliteStatement(db_, it->second.stmt, &it->second.lent);
}

StatusOr<int64_t> SqliteConnection::QueryInt(std::string_view sql) {
  KENNING_ASSIGN_OR_RETURN(SqliteStatement stmt, Prepare(sql));
  KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
  if (!row) return NotFoundError("no row for '" + std::string(sql) + "'");
  return stmt.Int(0);
}

int64_t SqliteConnection::LastInsertRowId() const { return sqlite3_last_insert_rowid(db_); }

int SqliteConnection::Changes() const { return sqlite3_changes(db_); }

}  // namespace kenning::ontology
