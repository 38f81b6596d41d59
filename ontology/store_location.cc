#include "ontology/store_location.h"

#include <atomic>

#include "ontology/sqlite_store.h"

namespace kenning::ontology {
namespace {

std::atomic<PostgresOpener> postgres_opener{nullptr};

}  // namespace

bool IsPostgresUri(std::string_view text) {
  return text.starts_with("postgresql://") || text.starts_with("postgres://");
}

void SetPostgresOpener(PostgresOpener opener) { postgres_opener.store(opener); }

StatusOr<std::unique_ptr<Store>> OpenStoreAt(const StoreLocation& where, StoreAccess access) {
  if (!where.data_dir.empty() && !where.store_uri.empty()) {
    return InvalidArgumentError(
        "give either --data DIR (SQLite) or --store postgresql://... (PostgreSQL), not both");
  }
  if (!where.store_uri.empty()) {
    if (!IsPostgresUri(where.store_uri)) {
      return InvalidArgumentError(
          "--store takes a PostgreSQL URI such as postgresql://kenning@db.example.org/kenning; "
          "for a folder of the SQLite store use --data DIR");
    }
    const PostgresOpener open = postgres_opener.load();
    if (open == nullptr) {
      return FailedPreconditionError(
          "this program has no PostgreSQL backend; run the command with kenning-full");
    }
    return open(where.store_uri);
  }
  if (where.data_dir.empty()) {
    return InvalidArgumentError(
        "name the store: --data DIR (SQLite) or --store postgresql://... (PostgreSQL)");
  }
  KENNING_ASSIGN_OR_RETURN(auto store, access == StoreAccess::kExisting
                                           ? SqliteStore::OpenExistingDataDir(where.data_dir)
                                           : SqliteStore::OpenDataDir(where.data_dir));
  return std::unique_ptr<Store>(std::move(store));
}

}  // namespace kenning::ontology
