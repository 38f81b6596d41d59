#ifndef KENNING_ONTOLOGY_SQLITE_SCHEMA_H_
#define KENNING_ONTOLOGY_SQLITE_SCHEMA_H_

#include <string_view>
#include <vector>

#include "base/status.h"
#include "ontology/sqlite_connection.h"

namespace kenning::ontology {

//! The schema version a current kenning writes (PRAGMA user_version).
//!   1: skills, concepts (+aliases), relations, statements (+history),
//!      API tokens, the audit trail and its head.
//!   2: concept kinds (reference environments as concepts), memory
//!      experiences, observations, feedback prompts, reference sets,
//!      calibration reports.
//!   3: the prompt each observation joined.
inline constexpr int kSchemaVersion = 4;

//! The SQL that takes a database from version i to i + 1 (index i); never
//! edit a released step, append a new one.
const std::vector<std::string_view>& SchemaMigrations();

//! Brings the database to kSchemaVersion, one transaction per step (a crash
//! leaves it at a whole earlier version). FailedPrecondition when the file
//! is newer than this kenning.
Status MigrateSchema(SqliteConnection& db);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SQLITE_SCHEMA_H_
