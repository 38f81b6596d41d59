#ifndef KENNING_ONTOLOGY_SQLITE_CONNECTION_H_
#define KENNING_ONTOLOGY_SQLITE_CONNECTION_H_

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/status_or.h"
#include "ontology/sql_connection.h"

struct sqlite3;
struct sqlite3_stmt;

namespace kenning::ontology {

//! One prepared statement. Parameters are 1-based, columns 0-based.
//! Not thread-safe (belongs to its connection).
class SqliteStatement : public SqlBinds<SqliteStatement> {
 public:
  //! With `lent`, the statement belongs to its connection's cache: the
  //! destructor resets it, clears its bindings and sets *lent to false
  //! instead of finalizing it.
  SqliteStatement(sqlite3* db, sqlite3_stmt* stmt, bool* lent = nullptr)
      : db_(db), stmt_(stmt), lent_(lent) {}
  ~SqliteStatement();
  SqliteStatement(SqliteStatement&& other) noexcept;
  SqliteStatement& operator=(SqliteStatement&&) = delete;
  SqliteStatement(const SqliteStatement&) = delete;

  SqliteStatement& BindInt(int index, int64_t value);
  SqliteStatement& BindDouble(int index, double value);
  SqliteStatement& BindText(int index, std::string_view value);
  SqliteStatement& BindBlob(int index, BlobRef blob);
  SqliteStatement& BindNull(int index);

  //! True when a row is available, false when done.
  StatusOr<bool> Step();
  //! Steps to completion, expecting no rows.
  Status Run();

  bool IsNull(int column) const;
  int64_t Int(int column) const;
  double Double(int column) const;
  std::string Text(int column) const;
  std::string Blob(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_;
  bool* lent_;
  Status bind_error_;
};

//! One SQLite connection. Not thread-safe: use from one thread at a time.
class SqliteConnection {
 public:
  //! `read_only` opens without write access; `busy_timeout_ms` is how long a
  //! statement waits for another process's lock before Unavailable; `vfs`
  //! names a registered sqlite3_vfs (empty: the default).
  static StatusOr<std::unique_ptr<SqliteConnection>> Open(const std::filesystem::path& path,
                                                          bool read_only, int busy_timeout_ms,
                                                          const std::string& vfs = "");
  ~SqliteConnection();
  SqliteConnection(const SqliteConnection&) = delete;
  SqliteConnection& operator=(const SqliteConnection&) = delete;

  //! Runs one or more statements without parameters.
  Status Exec(std::string_view sql);
  StatusOr<SqliteStatement> Prepare(std::string_view sql);
  //! The same for a statement run many times (fixed SQL text): prepared once
  //! per connection and kept; a second use while the first is alive gets a
  //! fresh statement.
  StatusOr<SqliteStatement> PrepareCached(std::string_view sql);
  //! The first column of the first row as an integer (NotFound when no row).
  StatusOr<int64_t> QueryInt(std::string_view sql);

  int64_t LastInsertRowId() const;
  int Changes() const;
  sqlite3* raw() { return db_; }

 private:
  struct Cached {
    sqlite3_stmt* stmt = nullptr;
    bool lent = false;
  };

  explicit SqliteConnection(sqlite3* db) : db_(db) {}
  // sqlite3_prepare_v2, its failure as a Status naming the SQL.
  StatusOr<sqlite3_stmt*> Compile(std::string_view sql);
  sqlite3* db_;
  std::map<std::string, Cached, std::less<>> cache_;  // nodes stay put: lent flags
};

//! Maps an SQLite result code to a Status: BUSY/LOCKED and FULL/IOERR (a full
//! or failing disk) -> Unavailable, CORRUPT/NOTADB -> DataLoss, CONSTRAINT ->
//! Conflict, CANTOPEN/PERM/READONLY -> FailedPrecondition, else Internal.
Status SqliteError(sqlite3* db, int rc, std::string_view what);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SQLITE_CONNECTION_H_
