#ifndef KENNING_TESTS_ONTOLOGY_STORE_BACKENDS_H_
#define KENNING_TESTS_ONTOLOGY_STORE_BACKENDS_H_

// The Store contract tests run once per backend: SQLite in a temporary
// folder, PostgreSQL in a fresh database of a real server that the test
// binary shares (started once; see postgres_cluster.h).

#include <gtest/gtest.h>

#include <memory>
#include <ostream>
#include <string>

#include "ontology/clock.h"
#include "ontology/store.h"
#include "tests/ontology/temp_dir.h"

namespace kenning::ontology {

enum class Backend { kSqlite, kPostgres };

//! "Sqlite" or "Postgres", for test names.
std::string BackendName(const ::testing::TestParamInfo<Backend>& info);
//! The same in gtest's messages.
inline void PrintTo(Backend backend, std::ostream* out) {
  *out << (backend == Backend::kSqlite ? "Sqlite" : "Postgres");
}

//! SQL run on a connection of its own, behind the store's back (to tamper
//! with stored rows or to look at them).
class RawSql {
 public:
  virtual ~RawSql() = default;
  //! Runs `sql`, failing the test on error.
  virtual void Exec(const std::string& sql) = 0;
  //! True when the database refuses `sql`.
  virtual bool Fails(const std::string& sql) = 0;
  //! The first column of the first row as text ("" when none).
  virtual std::string Text(const std::string& sql) = 0;
  //! `hex` (pairs of hex digits) as a byte-string literal of the backend's SQL.
  virtual std::string Bytes(const std::string& hex) = 0;
  //! Lets the next statements update and delete audit rows (drops or
  //! disables the backend's append-only triggers).
  virtual void AllowAuditTampering() = 0;
};

//! A fixture whose tests run on each backend (KENNING_STORE_TESTS). Each
//! test has its own store location; PostgreSQL tests skip, saying what to
//! install, where the server binaries are missing.
class StoreTest : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override;
  void TearDown() override;

  Backend backend() const { return GetParam(); }
  //! Opens a store on this test's location (again: a second instance, as a
  //! restart or another replica would), failing the test on error.
  std::unique_ptr<Store> OpenStore(Clock clock = NowUnixMillis);
  StatusOr<std::unique_ptr<Store>> TryOpenStore(Clock clock = NowUnixMillis);
  //! A store on a second, empty location of the same backend.
  std::unique_ptr<Store> OpenOtherStore();
  std::unique_ptr<RawSql> Raw();
  //! Where the store is: the SQLite file, or the PostgreSQL URI.
  std::string location() const;

 private:
  //! One store location: a folder, or (PostgreSQL) a database made for it.
  struct Place {
    TempDir dir;
    std::string database;
    std::string uri;
  };
  //! Creates the database of `place` (PostgreSQL).
  void MakeDatabase(Place& place);
  StatusOr<std::unique_ptr<Store>> TryOpen(const Place& place, Clock clock);

  Place place_;
  std::unique_ptr<Place> other_;
};

}  // namespace kenning::ontology

//! Runs the TEST_P tests of `suite` (a StoreTest) on SQLite and PostgreSQL.
#define KENNING_STORE_TESTS(suite)                                                     \
  INSTANTIATE_TEST_SUITE_P(Backends, suite,                                            \
                           ::testing::Values(::kenning::ontology::Backend::kSqlite,    \
                                             ::kenning::ontology::Backend::kPostgres), \
                           ::kenning::ontology::BackendName)

#endif  // KENNING_TESTS_ONTOLOGY_STORE_BACKENDS_H_
