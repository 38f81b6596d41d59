#ifndef KENNING_ONTOLOGY_POSTGRES_POSTGRES_STORE_H_
#define KENNING_ONTOLOGY_POSTGRES_POSTGRES_STORE_H_

#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "ontology/clock.h"
#include "ontology/connection_pool.h"
#include "ontology/postgres/postgres_connection.h"
#include "ontology/sql_store.h"

namespace kenning::ontology {

struct PostgresStoreOptions {
  Clock clock = NowUnixMillis;  //!< time source for every stored time; must be thread-safe
  int lock_timeout_ms = 5000;   //!< wait for another writer (any replica) this long
  size_t max_idle_readers = 8;  //!< reader connections kept open between calls
};

//! The server store: one PostgreSQL database that several kenning processes
//! (replicas) may share. Every write is one READ COMMITTED transaction that
//! first locks the audit head row (SELECT ... FOR UPDATE), so writers of all
//! replicas run one after the other, each sees what the one before committed,
//! and the audit chain grows from its real head: it cannot fork (the schema
//! also refuses two rows with one prev_hash). Within a process one writer
//! connection is serialised by a mutex; readers take pooled connections and
//! read one REPEATABLE READ snapshot without waiting for writers. A lost
//! connection is Unavailable for the call that saw it and is reconnected for
//! the next. Thread-safe.
class PostgresStore final : public SqlStore {
 public:
  //! Connects to `uri` (postgresql://user:password@host:port/database, or
  //! libpq's key=value form) and migrates the database to
  //! kPostgresSchemaVersion. The database must exist.
  static StatusOr<std::unique_ptr<PostgresStore>> Open(const std::string& uri,
                                                       PostgresStoreOptions options = {});
  ~PostgresStore() override;

  //! LISTEN/NOTIFY on two more connections (PostgresChangeSignal).
  StatusOr<std::unique_ptr<ChangeSignal>> OpenChangeSignal() override;

 private:
  PostgresStore(std::string uri, PostgresStoreOptions options,
                std::unique_ptr<PostgresConnection> writer);
  Status WriteTransaction(const Body& body) override;
  Status ReadTransaction(const Body& body) override;

  std::string uri_;
  PostgresStoreOptions options_;
  std::mutex writer_mutex_;
  std::unique_ptr<PostgresConnection> writer_;
  ConnectionPool<PostgresConnection> readers_;
};

//! Lets OpenStoreAt open PostgreSQL store URIs in this program (see
//! SetPostgresOpener in ontology/store_location.h). Idempotent.
void EnablePostgresStores();

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_POSTGRES_POSTGRES_STORE_H_
