#include "ontology/store_location.h"

#include "ontology/postgres_store.h"
#include "ontology/sqlite_store.h"

namespace kenning::ontology {

StatusOr<std::unique_ptr<Store>> OpenStoreAt(const StoreLocation& where, StoreAccess access) {
  if (!where.data_dir.empty() && !where.store_uri.empty()) {
    return InvalidArgumentError(
        "give either --data DIR (SQLite) or --store postgresql://... (PostgreSQL), not both");
  }
  if (!where.store_uri.empty()) {
    if (!PostgresStore::IsUri(where.store_uri)) {
      return InvalidArgumentError(
          "--store takes a PostgreSQL URI such as postgresql://kenning@db.example.org/kenning; "
          "for a folder of the SQLite store use --data DIR");
    }
    KENNING_ASSIGN_OR_RETURN(auto store, PostgresStore::Open(where.store_uri));
    return std::unique_ptr<Store>(std::move(store));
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
