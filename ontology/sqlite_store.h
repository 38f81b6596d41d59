#ifndef KENNING_ONTOLOGY_SQLITE_STORE_H_
#define KENNING_ONTOLOGY_SQLITE_STORE_H_

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include "ontology/clock.h"
#include "ontology/connection_pool.h"
#include "ontology/sql_store.h"
#include "ontology/sqlite_connection.h"

namespace kenning::ontology {

struct SqliteStoreOptions {
  Clock clock = NowUnixMillis;  //!< time source for every stored time; must be thread-safe
  int busy_timeout_ms = 5000;   //!< wait for another process's lock this long
  size_t max_idle_readers = 8;  //!< reader connections kept open between calls
  //! The registered sqlite3_vfs every connection opens through (empty: the
  //! default); tests register one that injects I/O errors.
  std::string vfs;
};

//! The embedded store: one SQLite file in WAL mode with synchronous=FULL (a
//! commit that returned is on disk). One writer connection serialised by a
//! mutex, every write in BEGIN IMMEDIATE (which also serialises it with other
//! processes); readers use their own connections from a pool and see the last
//! committed state without waiting. Writes waiting at the same time share a
//! commit (SqlStore's group commit). Thread-safe.
class SqliteStore final : public SqlStore {
 public:
  //! Opens or creates the database file and migrates it to kSchemaVersion.
  static StatusOr<std::unique_ptr<SqliteStore>> Open(const std::filesystem::path& file,
                                                     SqliteStoreOptions options = {});
  //! Opens DIR/kenning.db, creating DIR when missing.
  static StatusOr<std::unique_ptr<SqliteStore>> OpenDataDir(const std::filesystem::path& dir,
                                                            SqliteStoreOptions options = {});
  //! Like OpenDataDir, but NotFound when DIR/kenning.db does not exist yet
  //! (for commands that only read or change an existing store).
  static StatusOr<std::unique_ptr<SqliteStore>> OpenExistingDataDir(
      const std::filesystem::path& dir, SqliteStoreOptions options = {});
  ~SqliteStore() override;

  const std::filesystem::path& path() const { return path_; }

 private:
  Status WriteTransaction(const Body& body) override;
  Status ReadTransaction(const Body& body) override;
  SqliteStore(std::filesystem::path path, SqliteStoreOptions options,
              std::unique_ptr<SqliteConnection> writer);

  std::filesystem::path path_;
  SqliteStoreOptions options_;
  std::mutex writer_mutex_;
  std::unique_ptr<SqliteConnection> writer_;
  ConnectionPool<SqliteConnection> readers_;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SQLITE_STORE_H_
