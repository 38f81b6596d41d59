#ifndef KENNING_ONTOLOGY_POSTGRES_POSTGRES_CONNECTION_H_
#define KENNING_ONTOLOGY_POSTGRES_POSTGRES_CONNECTION_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "base/status_or.h"
#include "ontology/sql_connection.h"

struct pg_conn;
struct pg_result;

namespace kenning::ontology {

//! Owns a libpq result (PQclear on destruction).
struct PgResultDeleter {
  void operator()(pg_result* result) const;
};
using PgResult = std::unique_ptr<pg_result, PgResultDeleter>;

//! One libpq connection, speaking the shared store SQL (ontology/
//! sql_connection.h): `?` and `?N` parameters become `$N`, every query goes
//! through PQexecParams with its values as parameters (text, or binary for
//! BLOBs), results are read as text. Not thread-safe: one thread at a time.
class PostgresConnection final : public SqlConnection {
 public:
  //! Connects to `uri` (a libpq connection URI or key=value string) with
  //! client encoding UTF8; lock waits end after `lock_timeout_ms` with
  //! Unavailable. FailedPrecondition (naming the server, never the password)
  //! when the server cannot be reached or refuses the login or database.
  static StatusOr<std::unique_ptr<PostgresConnection>> Open(const std::string& uri,
                                                            int lock_timeout_ms);
  ~PostgresConnection() override;
  PostgresConnection(const PostgresConnection&) = delete;
  PostgresConnection& operator=(const PostgresConnection&) = delete;

  Status Exec(std::string_view sql) override;
  StatusOr<SqlQuery> Prepare(std::string_view sql) override;
  int64_t Changes() const override { return changes_; }
  Status IdsWereGiven(std::string_view table) override;

  //! False once the connection to the server is lost.
  bool alive() const;
  //! Reconnects with the same parameters (after the server restarted);
  //! true when the connection works again.
  bool Reset();
  //! "database D on server S as user U", for messages.
  std::string Describe() const;
  pg_conn* raw() { return conn_; }

 private:
  friend class PostgresCursor;
  PostgresConnection(pg_conn* conn, int lock_timeout_ms)
      : conn_(conn), lock_timeout_ms_(lock_timeout_ms) {}
  Status Configure();

  pg_conn* conn_;
  int lock_timeout_ms_;
  int64_t changes_ = 0;
};

//! The store SQL with `?` / `?N` parameters written as PostgreSQL's `$N`
//! (a bare `?` is one more than the largest number so far, as in SQLite);
//! text in quotes is left alone.
std::string PostgresPlaceholders(std::string_view sql);

//! Maps a failed libpq call to a Status by SQLSTATE: integrity violations
//! (23xxx) -> Conflict; serialization failures, deadlocks, lock timeouts,
//! lost connections, a server shutting down or out of disk -> Unavailable;
//! bad values (22xxx) -> InvalidArgument; corrupt data (XX001, XX002) ->
//! DataLoss; missing rights or database -> FailedPrecondition; else
//! Internal. `result` may be null (then the connection's error is used).
Status PostgresError(pg_conn* conn, const pg_result* result, std::string_view what);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_POSTGRES_POSTGRES_CONNECTION_H_
