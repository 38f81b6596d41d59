#ifndef KENNING_ONTOLOGY_STORE_LOCATION_H_
#define KENNING_ONTOLOGY_STORE_LOCATION_H_

#include <memory>
#include <string>
#include <string_view>

#include "base/status_or.h"
#include "ontology/store.h"

namespace kenning::ontology {

//! Where a command's store is (its --data and --store flags): one of them.
struct StoreLocation {
  std::string data_dir;   //!< SQLite: the folder holding kenning.db
  std::string store_uri;  //!< PostgreSQL: postgresql://user[:password]@host[:port]/database
};

enum class StoreAccess {
  kCreate,    //!< a missing SQLite file is created (PostgreSQL: the database must exist)
  kExisting,  //!< NotFound when the SQLite file does not exist yet
};

//! True when `text` is a PostgreSQL URI (postgresql:// or postgres://).
bool IsPostgresUri(std::string_view text);

//! How this program opens a PostgreSQL store URI. The PostgreSQL backend is
//! its own library (ontology/postgres/, libpq), set here by
//! EnablePostgresStores() (ontology/postgres/postgres_store.h); a program
//! without it (the light `kenning`, which hands --store commands to
//! kenning-full) leaves it unset.
using PostgresOpener = StatusOr<std::unique_ptr<Store>> (*)(const std::string& uri);
void SetPostgresOpener(PostgresOpener opener);

//! Opens the store at `where`, migrating its schema: a PostgresStore for a
//! store URI, else a SqliteStore in the data folder. InvalidArgument when
//! both or neither are given, or the URI is not postgresql:// or
//! postgres://; FailedPrecondition for a URI in a program without the
//! PostgreSQL backend. Errors never show a password.
StatusOr<std::unique_ptr<Store>> OpenStoreAt(const StoreLocation& where,
                                             StoreAccess access = StoreAccess::kCreate);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_STORE_LOCATION_H_
