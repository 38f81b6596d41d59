#ifndef KENNING_TESTS_ONTOLOGY_POSTGRES_CLUSTER_H_
#define KENNING_TESTS_ONTOLOGY_POSTGRES_CLUSTER_H_

#include <filesystem>
#include <string>

#include "base/status_or.h"

namespace kenning::ontology {

//! A real PostgreSQL server for the tests, in a folder of its own: the
//! cluster in DIR/data, its unix socket in DIR (no TCP), its log in
//! DIR/server.log, one superuser "kenning" with trust authentication.
//! initdb refuses to run as root, so a root process runs initdb and the
//! server as the user "postgres" (Debian's package creates it), or "nobody",
//! and gives it DIR.
class PostgresCluster {
 public:
  //! The folder of initdb and pg_ctl: $KENNING_PG_BIN when set, else
  //! Debian's /usr/lib/postgresql/15/bin; NotFound (naming the package to
  //! install) when they are not there.
  static StatusOr<std::filesystem::path> FindBinaries();
  //! Starts a new cluster in DIR (created if missing; it must be empty).
  static StatusOr<PostgresCluster> Start(const std::filesystem::path& dir);
  //! The running cluster that Start left in DIR (for another process).
  static StatusOr<PostgresCluster> Attach(const std::filesystem::path& dir);

  //! Stops the server (immediately: nothing in it is kept) and removes DIR.
  Status Stop();
  //! The URI of `database` on this server.
  std::string Uri(const std::string& database) const;
  //! CREATE DATABASE / DROP DATABASE ... WITH (FORCE) (closing its connections).
  Status CreateDatabase(const std::string& name) const;
  Status DropDatabase(const std::string& name) const;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  PostgresCluster(std::filesystem::path dir, std::filesystem::path bin)
      : dir_(std::move(dir)), bin_(std::move(bin)) {}
  //! Runs SQL on the maintenance database "postgres".
  Status Admin(const std::string& sql) const;

  std::filesystem::path dir_;
  std::filesystem::path bin_;
};

}  // namespace kenning::ontology

#endif  // KENNING_TESTS_ONTOLOGY_POSTGRES_CLUSTER_H_
