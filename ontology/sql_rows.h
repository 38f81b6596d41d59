#ifndef KENNING_ONTOLOGY_SQL_ROWS_H_
#define KENNING_ONTOLOGY_SQL_ROWS_H_

// Internal to the SQL stores (SQLite, PostgreSQL): reading and writing the knowledge tables on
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
#include "ontology/sql_connection.h"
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

StatusOr<std::vector<Skill>> LoadSkills(SqlConnection& db);
//! NotFound when no skill has this name (case-insensitive).
StatusOr<Skill> LoadSkill(SqlConnection& db, std::string_view name);
//! Inserts with the given id (0: assigned); returns the id.
StatusOr<int64_t> InsertSkill(SqlConnection& db, const Skill& skill);
//! Writes the skill's settings and version (by id).
Status UpdateSkillRow(SqlConnection& db, const Skill& skill);

StatusOr<std::vector<Concept>> LoadConcepts(SqlConnection& db);
StatusOr<Concept> LoadConcept(SqlConnection& db, int64_t id);
//! Inserts with the given id (0: assigned) and its aliases; returns the id.
StatusOr<int64_t> InsertConcept(SqlConnection& db, const Concept& concept_value);

StatusOr<std::vector<Relation>> LoadRelations(SqlConnection& db);
StatusOr<int64_t> InsertRelation(SqlConnection& db, const Relation& relation);

StatusOr<KnowledgeGraph> LoadGraphFrom(SqlConnection& db);

StatusOr<std::vector<CompetenceStatement>> LoadStatements(SqlConnection& db,
                                                          const StatementFilter& filter);
StatusOr<CompetenceStatement> LoadStatement(SqlConnection& db, int64_t id);
//! Every version of statement `id`, oldest first; NotFound when it does not exist.
StatusOr<std::vector<CompetenceStatement>> LoadStatementHistory(SqlConnection& db, int64_t id);
StatusOr<int64_t> InsertStatement(SqlConnection& db, const CompetenceStatement& statement);
//! Writes the row's current fields as version `statement.version` of its history.
Status InsertStatementHistory(SqlConnection& db, const CompetenceStatement& statement,
                              std::string_view change);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SQL_ROWS_H_
