#include "ontology/sqlite_rows.h"

#include <optional>
#include <string>
#include <unordered_map>

#include "ontology/json_mapping.h"

namespace kenning::ontology {
namespace {

constexpr std::string_view kStatementColumns =
    "id, polarity, concept_text, skill, weight, note, source_text, author, updated_by, "
    "created_at, updated_at, version, deleted";

StatusOr<CompetenceStatement> StatementFromRow(const SqliteStatement& row) {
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
StatusOr<Skill> SkillFromRow(const SqliteStatement& row) {
  Skill s{row.Int(0), NormalizeName(row.Text(1)), row.Text(2), row.Text(3), row.Text(4)};
  s.version = row.Int(6);
  auto settings = ParseJson(row.Text(5), "skill settings");
  if (!settings.ok() || !FromJson(*settings, &s.settings).ok()) {
    return DataLossError("the settings of skill '" + s.name + "' are corrupt");
  }
  return s;
}

}  // namespace

StatusOr<std::vector<Skill>> LoadSkills(SqliteConnection& db) {
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare(std::string(kSkillColumns) + "ORDER BY id"));
  std::vector<Skill> out;
  while (true) {
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row) break;
    KENNING_ASSIGN_OR_RETURN(Skill s, SkillFromRow(stmt));
    out.push_back(std::move(s));
  }
  return out;
}

StatusOr<Skill> LoadSkill(SqliteConnection& db, std::string_view name) {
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

Status InsertSkill(SqliteConnection& db, const Skill& s) {
  KENNING_ASSIGN_OR_RETURN(
      auto stmt, db.Prepare("INSERT INTO skills (id, name, description, created_by, created_at, "
                            "settings, version) VALUES (?, ?, ?, ?, ?, ?, ?)"));
  stmt.BindAll(s.id == 0 ? std::optional<int64_t>() : std::optional<int64_t>(s.id), s.name,
               s.description, s.created_by, s.created_at, DumpJson(ToJson(s.settings)), s.version);
  return stmt.Run();
}

Status UpdateSkillRow(SqliteConnection& db, const Skill& s) {
  KENNING_ASSIGN_OR_RETURN(auto stmt,
                           db.Prepare("UPDATE skills SET settings = ?, version = ? WHERE id = ?"));
  stmt.BindAll(DumpJson(ToJson(s.settings)), s.version, s.id);
  return stmt.Run();
}

StatusOr<std::vector<Concept>> LoadConcepts(SqliteConnection& db) {
  KENNING_ASSIGN_OR_RETURN(
      auto stmt,
      db.Prepare(
          "SELECT id, name, phrase, kind, created_by, created_at FROM concepts ORDER BY id"));
  std::vector<Concept> out;
  std::unordered_map<int64_t, size_t> index;
  while (true) {
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row) break;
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
  }
  KENNING_ASSIGN_OR_RETURN(
      auto aliases,
      db.Prepare("SELECT concept_id, alias FROM concept_aliases ORDER BY concept_id, position"));
  while (true) {
    KENNING_ASSIGN_OR_RETURN(bool row, aliases.Step());
    if (!row) break;
    auto it = index.find(aliases.Int(0));
    if (it != index.end()) out[it->second].aliases.push_back(aliases.Text(1));
  }
  return out;
}

StatusOr<Concept> LoadConcept(SqliteConnection& db, int64_t id) {
  KENNING_ASSIGN_OR_RETURN(std::vector<Concept> all, LoadConcepts(db));
  for (Concept& c : all) {
    if (c.id == id) return std::move(c);
  }
  return NotFoundError("no concept with id " + std::to_string(id));
}

StatusOr<int64_t> InsertConcept(SqliteConnection& db, const Concept& c) {
  KENNING_ASSIGN_OR_RETURN(auto stmt,
                           db.Prepare("INSERT INTO concepts (id, name, phrase, kind, created_by, "
                                      "created_at) VALUES (?, ?, ?, ?, ?, ?)"));
  stmt.BindAll(c.id == 0 ? std::optional<int64_t>() : std::optional<int64_t>(c.id), c.name,
               c.phrase, ConceptKindName(c.kind), c.created_by, c.created_at);
  KENNING_RETURN_IF_ERROR(stmt.Run());
  int64_t id = db.LastInsertRowId();
  for (size_t i = 0; i < c.aliases.size(); ++i) {
    KENNING_ASSIGN_OR_RETURN(
        auto alias,
        db.Prepare("INSERT INTO concept_aliases (concept_id, position, alias) VALUES (?, ?, ?)"));
    alias.BindAll(id, static_cast<int64_t>(i), c.aliases[i]);
    KENNING_RETURN_IF_ERROR(alias.Run());
  }
  return id;
}

StatusOr<std::vector<Relation>> LoadRelations(SqliteConnection& db) {
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("SELECT id, from_id, to_id, type, weight, author, "
                                                 "created_at FROM relations ORDER BY id"));
  std::vector<Relation> out;
  while (true) {
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row) break;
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
  }
  return out;
}

StatusOr<int64_t> InsertRelation(SqliteConnection& db, const Relation& r) {
  KENNING_ASSIGN_OR_RETURN(
      auto stmt, db.Prepare("INSERT INTO relations (id, from_id, to_id, type, weight, author, "
                            "created_at) VALUES (?, ?, ?, ?, ?, ?, ?)"));
  stmt.BindAll(r.id == 0 ? std::optional<int64_t>() : std::optional<int64_t>(r.id), r.from, r.to,
               RelationTypeName(r.type), r.weight, r.author, r.created_at);
  KENNING_RETURN_IF_ERROR(stmt.Run());
  return db.LastInsertRowId();
}

StatusOr<KnowledgeGraph> LoadGraphFrom(SqliteConnection& db) {
  KENNING_ASSIGN_OR_RETURN(auto concepts, LoadConcepts(db));
  KENNING_ASSIGN_OR_RETURN(auto relations, LoadRelations(db));
  auto graph = KnowledgeGraph::Build(concepts, relations);
  if (!graph.ok()) {
    return DataLossError("the stored knowledge graph breaks its rules: " +
                         graph.status().message());
  }
  return graph;
}

StatusOr<std::vector<CompetenceStatement>> LoadStatements(SqliteConnection& db,
                                                          const StatementFilter& filter) {
  std::string sql = "SELECT " + std::string(kStatementColumns) + " FROM statements WHERE 1";
  if (!filter.skill.empty()) sql += " AND skill = ?1 COLLATE NOCASE";
  if (!filter.include_deleted) sql += " AND deleted = 0";
  sql += " ORDER BY id";
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare(sql));
  if (!filter.skill.empty()) stmt.Bind(1, filter.skill);
  std::vector<CompetenceStatement> out;
  while (true) {
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row) break;
    KENNING_ASSIGN_OR_RETURN(auto s, StatementFromRow(stmt));
    out.push_back(std::move(s));
  }
  return out;
}

StatusOr<CompetenceStatement> LoadStatement(SqliteConnection& db, int64_t id) {
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("SELECT " + std::string(kStatementColumns) +
                                                 " FROM statements WHERE id = ?"));
  stmt.BindAll(id);
  KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
  if (!row) return NotFoundError("no statement with id " + std::to_string(id));
  return StatementFromRow(stmt);
}

StatusOr<std::vector<CompetenceStatement>> LoadStatementHistory(SqliteConnection& db, int64_t id) {
  KENNING_RETURN_IF_ERROR(LoadStatement(db, id).status());
  // The same columns as kStatementColumns; author and created_at come from the statement.
  KENNING_ASSIGN_OR_RETURN(
      auto stmt,
      db.Prepare("SELECT h.statement_id, h.polarity, h.concept_text, h.skill, h.weight, h.note, "
                 "h.source_text, s.author, h.changed_by, s.created_at, h.changed_at, h.version, "
                 "h.deleted FROM statement_history h JOIN statements s ON s.id = "
                 "h.statement_id WHERE h.statement_id = ? ORDER BY h.version"));
  stmt.BindAll(id);
  std::vector<CompetenceStatement> out;
  while (true) {
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row) break;
    KENNING_ASSIGN_OR_RETURN(auto s, StatementFromRow(stmt));
    out.push_back(std::move(s));
  }
  return out;
}

StatusOr<int64_t> InsertStatement(SqliteConnection& db, const CompetenceStatement& s) {
  KENNING_ASSIGN_OR_RETURN(auto stmt,
                           db.Prepare("INSERT INTO statements (" + std::string(kStatementColumns) +
                                      ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"));
  stmt.BindAll(s.id == 0 ? std::optional<int64_t>() : std::optional<int64_t>(s.id),
               PolarityName(s.polarity), s.concept_text, s.skill, s.weight, s.note, s.source_text,
               s.author, s.updated_by, s.created_at, s.updated_at, s.version, s.deleted);
  KENNING_RETURN_IF_ERROR(stmt.Run());
  return db.LastInsertRowId();
}

Status InsertStatementHistory(SqliteConnection& db, const CompetenceStatement& s,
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
