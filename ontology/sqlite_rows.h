#ifndef KENNING_ONTOLOGY_SQLITE_ROWS_H_
#define KENNING_ONTOLOGY_SQLITE_ROWS_H_

// Internal to the SQLite store: reading and writing the knowledge tables on
// one connection, inside whatever transaction the caller holds.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/status_or.h"
#include "ontology/audit_record.h"
#include "ontology/competence_statement.h"
#include "ontology/concept.h"
#include "ontology/knowledge_graph.h"
#include "ontology/skill.h"
#include "ontology/sqlite_connection.h"
#include "ontology/store.h"

namespace kenning::ontology {

//! The audit entry of a successful change by `actor`.
inline AuditEntry ChangeEntry(const Actor& actor, std::string action, std::string entity,
                              std::string entity_id, std::string details_json) {
  return {actor.name,           actor.role, std::move(action),      std::move(entity),
          std::move(entity_id), "ok",       std::move(details_json)};
}

//! InvalidArgument when the actor has no name (every change is attributed).
inline Status CheckActor(const Actor& actor) {
  if (actor.name.empty()) {
    return InvalidArgumentError("every change needs a named actor (token name or operator)");
  }
  return Status::Ok();
}

StatusOr<std::vector<Skill>> LoadSkills(SqliteConnection& db);
//! NotFound when no skill has this name (case-insensitive).
StatusOr<Skill> LoadSkill(SqliteConnection& db, std::string_view name);
Status InsertSkill(SqliteConnection& db, const Skill& skill);  //!< id 0: assigned
//! Writes the skill's settings and version (by id).
Status UpdateSkillRow(SqliteConnection& db, const Skill& skill);

StatusOr<std::vector<Concept>> LoadConcepts(SqliteConnection& db);
StatusOr<Concept> LoadConcept(SqliteConnection& db, int64_t id);
//! Inserts with the given id (0: assigned) and its aliases; returns the id.
StatusOr<int64_t> InsertConcept(SqliteConnection& db, const Concept& concept_value);

StatusOr<std::vector<Relation>> LoadRelations(SqliteConnection& db);
StatusOr<int64_t> InsertRelation(SqliteConnection& db, const Relation& relation);

StatusOr<KnowledgeGraph> LoadGraphFrom(SqliteConnection& db);

StatusOr<std::vector<CompetenceStatement>> LoadStatements(SqliteConnection& db,
                                                          const StatementFilter& filter);
StatusOr<CompetenceStatement> LoadStatement(SqliteConnection& db, int64_t id);
//! Every version of statement `id`, oldest first; NotFound when it does not exist.
StatusOr<std::vector<CompetenceStatement>> LoadStatementHistory(SqliteConnection& db, int64_t id);
StatusOr<int64_t> InsertStatement(SqliteConnection& db, const CompetenceStatement& statement);
//! Writes the row's current fields as version `statement.version` of its history.
Status InsertStatementHistory(SqliteConnection& db, const CompetenceStatement& statement,
                              std::string_view change);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SQLITE_ROWS_H_
