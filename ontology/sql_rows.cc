#include "ontology/sql_rows.h"

#include <optional>
#include <string>
#include <unordered_map>

#include "ontology/json_mapping.h"

namespace kenning::ontology {
namespace {

// The columns of a statement after its id.
constexpr std::string_view kStatementFields =
    "polarity, concept_text, skill, weight, note, source_text, author, updated_by, created_at, "
    "updated_at, version, deleted";
std::string StatementColumns() { return "id, " + std::string(kStatementFields); }

StatusOr<CompetenceStatement> StatementFromRow(const SqlQuery& row) {
  CompetenceStatement s;
  s.id = row.Int(0);
  auto polarity = ParsePolarity(row.Text(1));
  if (!polarity.ok()) return DataLossError("statement " + std::to_string(s.id) + " is corrupt");
  s.polarity = *polarity;
  s.concept_text = row.Text(2);
  s.skill = NormalizeName(row.Text(3));  // folded, as SkillFromRow
  s.weight = row.OptionalDouble(4);
  s.note = row.Text(5);
  s.source_text = row.Text(6);
  s.author = row.Text(7);
  s.updated_by = row.Text(8);
  s.created_at = row.Text(9);
  s.updated_at = row.Text(10);
  s.version = row.Int(11);
  s.deleted = row.Int(12) != 0;
  return s;
}

constexpr std::string_view kSkillColumns =
    "SELECT id, name, description, created_by, created_at, settings, version FROM skills ";

// Names are stored folded; a row from before that rule is folded as read, so
// it names the same skill as the memory and prompts that always were.
StatusOr<Skill> SkillFromRow(const SqlQuery& row) {
  Skill s{row.Int(0), NormalizeName(row.Text(1)), row.Text(2), row.Text(3), row.Text(4)};
  s.version = row.Int(6);
  auto settings = ParseJson(row.Text(5), "skill settings");
  if (!settings.ok() || !FromJson(*settings, &s.settings).ok()) {
    return DataLossError("the settings of skill '" + s.name + "' are corrupt");
  }
  return s;
}

// Inserts a row of `table` with `values` for `columns`, and with `id` first
// when it is not 0 (imports keep their ids; otherwise the database picks one).
// Returns the row's id.
template <typename... Values>
StatusOr<int64_t> InsertRow(SqlConnection& db, std::string_view table, std::string_view columns,
                            int64_t id, const Values&... values) {
  std::string sql = "INSERT INTO " + std::string(table) + " (" + (id != 0 ? "id, " : "") +
                    std::string(columns) + ") VALUES (" + (id != 0 ? "?, " : "");
  for (size_t i = 0; i < sizeof...(Values); ++i) sql += i == 0 ? "?" : ", ?";
  sql += ") RETURNING id";
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare(sql));
  if (id != 0) stmt.Bind(1, id);
  stmt.BindFrom(id != 0 ? 2 : 1, values...);
  KENNING_ASSIGN_OR_RETURN(int64_t inserted, stmt.RunReturningId());
  if (id != 0) KENNING_RETURN_IF_ERROR(db.IdsWereGiven(table));
  return inserted;
}

}  // namespace

StatusOr<std::vector<Skill>> LoadSkills(SqlConnection& db) {
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare(std::string(kSkillColumns) + "ORDER BY id"));
  std::vector<Skill> out;
  KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
    KENNING_ASSIGN_OR_RETURN(Skill s, SkillFromRow(stmt));
    out.push_back(std::move(s));
    return Status::Ok();
  }));
  return out;
}

StatusOr<Skill> LoadSkill(SqlConnection& db, std::string_view name) {
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare(std::string(kSkillColumns) + "WHERE name = ?"));
  stmt.BindAll(name);
  KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
  if (!row) {
    return NotFoundError("no skill named '" + std::string(name) +
                         "'; an expert creates it with POST /v1/skills, or name none for the "
                         "default skill");
  }
  return SkillFromRow(stmt);
}

StatusOr<int64_t> InsertSkill(SqlConnection& db, const Skill& s) {
  return InsertRow(db, "skills", "name, description, created_by, created_at, settings, version",
                   s.id, s.name, s.description, s.created_by, s.created_at,
                   DumpJson(ToJson(s.settings)), s.version);
}

Status UpdateSkillRow(SqlConnection& db, const Skill& s) {
  KENNING_ASSIGN_OR_RETURN(auto stmt,
                           db.Prepare("UPDATE skills SET settings = ?, version = ? WHERE id = ?"));
  stmt.BindAll(DumpJson(ToJson(s.settings)), s.version, s.id);
  return stmt.Run();
}

StatusOr<std::vector<Concept>> LoadConcepts(SqlConnection& db) {
  KENNING_ASSIGN_OR_RETURN(
      auto stmt,
      db.Prepare(
          "SELECT id, name, phrase, kind, created_by, created_at FROM concepts ORDER BY id"));
  std::vector<Concept> out;
  std::unordered_map<int64_t, size_t> index;
  KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
    Concept c;
    c.id = stmt.Int(0);
    c.name = stmt.Text(1);
    c.phrase = stmt.Text(2);
    auto kind = ParseConceptKind(stmt.Text(3));
    if (!kind.ok()) return DataLossError("concept " + std::to_string(c.id) + " is corrupt");
    c.kind = *kind;
    c.created_by = stmt.Text(4);
    c.created_at = stmt.Text(5);
    index[c.id] = out.size();
    out.push_back(std::move(c));
    return Status::Ok();
  }));
  KENNING_ASSIGN_OR_RETURN(
      auto aliases,
      db.Prepare("SELECT concept_id, alias FROM concept_aliases ORDER BY concept_id, position"));
  KENNING_RETURN_IF_ERROR(aliases.ForEachRow([&]() -> Status {
    auto it = index.find(aliases.Int(0));
    if (it != index.end()) out[it->second].aliases.push_back(aliases.Text(1));
    return Status::Ok();
  }));
  return out;
}

StatusOr<Concept> LoadConcept(SqlConnection& db, int64_t id) {
  KENNING_ASSIGN_OR_RETURN(std::vector<Concept> all, LoadConcepts(db));
  for (Concept& c : all) {
    if (c.id == id) return std::move(c);
  }
  return NotFoundError("no concept with id " + std::to_string(id));
}

StatusOr<int64_t> InsertConcept(SqlConnection& db, const Concept& c) {
  KENNING_ASSIGN_OR_RETURN(
      int64_t id, InsertRow(db, "concepts", "name, phrase, kind, created_by, created_at", c.id,
                            c.name, c.phrase, ConceptKindName(c.kind), c.created_by, c.created_at));
  for (size_t i = 0; i < c.aliases.size(); ++i) {
    KENNING_ASSIGN_OR_RETURN(
        auto alias,
        db.Prepare("INSERT INTO concept_aliases (concept_id, position, alias) VALUES (?, ?, ?)"));
    alias.BindAll(id, static_cast<int64_t>(i), c.aliases[i]);
    KENNING_RETURN_IF_ERROR(alias.Run());
  }
  return id;
}

StatusOr<std::vector<Relation>> LoadRelations(SqlConnection& db) {
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("SELECT id, from_id, to_id, type, weight, author, "
                                                 "created_at FROM relations ORDER BY id"));
  std::vector<Relation> out;
  KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
    Relation r;
    r.id = stmt.Int(0);
    r.from = stmt.Int(1);
    r.to = stmt.Int(2);
    auto type = ParseRelationType(stmt.Text(3));
    if (!type.ok()) return DataLossError("relation " + std::to_string(r.id) + " is corrupt");
    r.type = *type;
    r.weight = stmt.OptionalDouble(4);
    r.author = stmt.Text(5);
    r.created_at = stmt.Text(6);
    out.push_back(std::move(r));
    return Status::Ok();
  }));
  return out;
}

StatusOr<int64_t> InsertRelation(SqlConnection& db, const Relation& r) {
  return InsertRow(db, "relations", "from_id, to_id, type, weight, author, created_at", r.id,
                   r.from, r.to, RelationTypeName(r.type), r.weight, r.author, r.created_at);
}

StatusOr<KnowledgeGraph> LoadGraphFrom(SqlConnection& db) {
  KENNING_ASSIGN_OR_RETURN(auto concepts, LoadConcepts(db));
  KENNING_ASSIGN_OR_RETURN(auto relations, LoadRelations(db));
  auto graph = KnowledgeGraph::Build(concepts, relations);
  if (!graph.ok()) {
    return DataLossError("the stored knowledge graph breaks its rules: " +
                         graph.status().message());
  }
  return graph;
}

StatusOr<std::vector<CompetenceStatement>> LoadStatements(SqlConnection& db,
                                                          const StatementFilter& filter) {
  std::string sql = "SELECT " + StatementColumns() + " FROM statements WHERE 1 = 1";
  if (!filter.skill.empty()) sql += " AND lower(skill) = lower(?1)";
  if (!filter.include_deleted) sql += " AND deleted = 0";
  sql += " ORDER BY id";
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare(sql));
  if (!filter.skill.empty()) stmt.Bind(1, filter.skill);
  std::vector<CompetenceStatement> out;
  KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
    KENNING_ASSIGN_OR_RETURN(auto s, StatementFromRow(stmt));
    out.push_back(std::move(s));
    return Status::Ok();
  }));
  return out;
}

StatusOr<CompetenceStatement> LoadStatement(SqlConnection& db, int64_t id) {
  KENNING_ASSIGN_OR_RETURN(
      auto stmt, db.Prepare("SELECT " + StatementColumns() + " FROM statements WHERE id = ?"));
  stmt.BindAll(id);
  KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
  if (!row) return NotFoundError("no statement with id " + std::to_string(id));
  return StatementFromRow(stmt);
}

StatusOr<std::vector<CompetenceStatement>> LoadStatementHistory(SqlConnection& db, int64_t id) {
  KENNING_RETURN_IF_ERROR(LoadStatement(db, id).status());
  // The same columns as StatementColumns(); author and created_at come from the statement.
  KENNING_ASSIGN_OR_RETURN(
      auto stmt,
      db.Prepare("SELECT h.statement_id, h.polarity, h.concept_text, h.skill, h.weight, h.note, "
                 "h.source_text, s.author, h.changed_by, s.created_at, h.changed_at, h.version, "
                 "h.deleted FROM statement_history h JOIN statements s ON s.id = "
                 "h.statement_id WHERE h.statement_id = ? ORDER BY h.version"));
  stmt.BindAll(id);
  std::vector<CompetenceStatement> out;
  KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
    KENNING_ASSIGN_OR_RETURN(auto s, StatementFromRow(stmt));
    out.push_back(std::move(s));
    return Status::Ok();
  }));
  return out;
}

StatusOr<int64_t> InsertStatement(SqlConnection& db, const CompetenceStatement& s) {
  return InsertRow(db, "statements", kStatementFields, s.id, PolarityName(s.polarity),
                   s.concept_text, s.skill, s.weight, s.note, s.source_text, s.author, s.updated_by,
                   s.created_at, s.updated_at, s.version, s.deleted);
}

Status InsertStatementHistory(SqlConnection& db, const CompetenceStatement& s,
                              std::string_view change) {
  KENNING_ASSIGN_OR_RETURN(
      auto stmt,
      db.Prepare("INSERT INTO statement_history (statement_id, version, change, polarity, "
                 "concept_text, skill, weight, note, source_text, deleted, changed_by, "
                 "changed_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"));
  stmt.BindAll(s.id, s.version, change, PolarityName(s.polarity), s.concept_text, s.skill, s.weight,
               s.note, s.source_text, s.deleted, s.updated_by, s.updated_at);
  return stmt.Run();
}

}  // namespace kenning::ontology
