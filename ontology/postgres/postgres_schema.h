#ifndef KENNING_ONTOLOGY_POSTGRES_POSTGRES_SCHEMA_H_
#define KENNING_ONTOLOGY_POSTGRES_POSTGRES_SCHEMA_H_

#include <string_view>
#include <vector>

#include "base/status.h"
#include "ontology/postgres/postgres_connection.h"

namespace kenning::ontology {

//! The schema version a current kenning writes in PostgreSQL (the one row of
//! table schema_version).
//!   1: the tables of SQLite schema version 4 (ontology/sqlite_schema.h), with
//!      identity ids, BYTEA embeddings, and an audit trail whose rows cannot
//!      be changed, removed or fork (prev_hash is unique).
inline constexpr int kPostgresSchemaVersion = 2;

//! The SQL that takes a database from version i to i + 1 (index i); never
//! edit a released step, append a new one.
const std::vector<std::string_view>& PostgresSchemaMigrations();

//! Brings the database to kPostgresSchemaVersion, one transaction per step
//! (PostgreSQL's DDL is transactional: a failed step leaves the version
//! before it), under an advisory lock so that replicas starting together
//! migrate once. FailedPrecondition when the database is newer than this
//! kenning, or is not UTF8.
Status MigratePostgresSchema(PostgresConnection& db);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_POSTGRES_POSTGRES_SCHEMA_H_
