#include "ontology/postgres/postgres_store.h"

#include <libpq-fe.h>

#include "ontology/postgres/postgres_change_signal.h"
#include "ontology/postgres/postgres_schema.h"
#include "ontology/store_location.h"

namespace kenning::ontology {
namespace {

// Ends the transaction `db` is in: COMMIT after `status` ok, else ROLLBACK.
// A COMMIT the server turned into a rollback (a statement had failed) is an
// error too.
Status EndTransaction(PostgresConnection& db, Status status) {
  if (!status.ok()) {
    (void)db.Exec("ROLLBACK");
    return status;
  }
  PgResult result(PQexec(db.raw(), "COMMIT"));
  if (PQresultStatus(result.get()) != PGRES_COMMAND_OK) {
    return PostgresError(db.raw(), result.get(), "committing");
  }
  if (std::string_view(PQcmdStatus(result.get())) != "COMMIT") {
    return InternalError("PostgreSQL rolled the transaction back instead of committing it");
  }
  return Status::Ok();
}

Status ConnectionLost(const PostgresConnection& db) {
  return UnavailableError("the connection to PostgreSQL (" + db.Describe() +
                          ") is lost and reconnecting failed; check that the server runs, "
                          "then retry");
}

}  // namespace

void EnablePostgresStores() {
  SetPostgresOpener([](const std::string& uri) -> StatusOr<std::unique_ptr<Store>> {
    KENNING_ASSIGN_OR_RETURN(auto store, PostgresStore::Open(uri));
    return std::unique_ptr<Store>(std::move(store));
  });
}

StatusOr<std::unique_ptr<PostgresStore>> PostgresStore::Open(const std::string& uri,
                                                             PostgresStoreOptions options) {
  KENNING_ASSIGN_OR_RETURN(auto writer, PostgresConnection::Open(uri, options.lock_timeout_ms));
  KENNING_RETURN_IF_ERROR(MigratePostgresSchema(*writer).WithContext(writer->Describe()));
  return std::unique_ptr<PostgresStore>(
      new PostgresStore(uri, std::move(options), std::move(writer)));
}

PostgresStore::PostgresStore(std::string uri, PostgresStoreOptions options,
                             std::unique_ptr<PostgresConnection> writer)
    : SqlStore(options.clock),
      uri_(std::move(uri)),
      options_(std::move(options)),
      writer_(std::move(writer)),
      readers_(options_.max_idle_readers) {}

PostgresStore::~PostgresStore() { StopQueuedWrites(); }

StatusOr<std::unique_ptr<ChangeSignal>> PostgresStore::OpenChangeSignal() {
  auto signal = PostgresChangeSignal::Open(uri_);
  // The store opened before, so a refusal now is the server's state, not the URI's.
  if (!signal.ok()) return UnavailableError(signal.status().message());
  return std::unique_ptr<ChangeSignal>(*std::move(signal));
}

Status PostgresStore::WriteTransaction(const Body& body) {
  std::lock_guard<std::mutex> lock(writer_mutex_);
  if (!writer_->alive() && !writer_->Reset()) return ConnectionLost(*writer_);
  KENNING_RETURN_IF_ERROR(writer_->Exec("BEGIN ISOLATION LEVEL READ COMMITTED"));
  // The lock every writer of the database takes first: the one that waited
  // reads, in each later statement, what the one before it committed.
  Status status = writer_->Exec("SELECT rows FROM audit_head WHERE id = 1 FOR UPDATE");
  if (status.ok()) status = body(*writer_);
  return EndTransaction(*writer_, std::move(status));
}

Status PostgresStore::ReadTransaction(const Body& body) {
  std::unique_ptr<PostgresConnection> reader = readers_.Take();
  if (reader != nullptr && !reader->alive() && !reader->Reset()) reader.reset();
  if (reader == nullptr) {
    auto opened = PostgresConnection::Open(uri_, options_.lock_timeout_ms);
    // The store opened before, so a refusal now is the server's state, not the URI's.
    if (!opened.ok()) return UnavailableError(opened.status().message());
    reader = *std::move(opened);
  }
  Status status = reader->Exec("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY");
  if (status.ok()) status = EndTransaction(*reader, body(*reader));
  if (reader->alive()) readers_.Give(std::move(reader));
  return status;
}

}  // namespace kenning::ontology
