// SqlStore: skills, concepts, relations, and knowledge import/export.

#include <algorithm>
#include <unordered_set>

#include "ontology/json_mapping.h"
#include "ontology/sql_rows.h"
#include "ontology/sql_store.h"

namespace kenning::ontology {
namespace {

std::string Trimmed(std::string_view text) {
  size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string_view::npos) return "";
  size_t end = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(begin, end - begin + 1));
}

ConceptDraft CleanDraft(const ConceptDraft& draft) {
  ConceptDraft out;
  out.name = Trimmed(draft.name);
  out.phrase = Trimmed(draft.phrase).empty() ? out.name : Trimmed(draft.phrase);
  for (const std::string& alias : draft.aliases) out.aliases.push_back(Trimmed(alias));
  out.kind = draft.kind;
  return out;
}

Status WriteAliases(SqlConnection& db, int64_t id, const std::vector<std::string>& aliases) {
  KENNING_ASSIGN_OR_RETURN(auto clear,
                           db.Prepare("DELETE FROM concept_aliases WHERE concept_id = ?"));
  clear.BindAll(id);
  KENNING_RETURN_IF_ERROR(clear.Run());
  for (size_t i = 0; i < aliases.size(); ++i) {
    KENNING_ASSIGN_OR_RETURN(
        auto insert,
        db.Prepare("INSERT INTO concept_aliases (concept_id, position, alias) VALUES (?, ?, ?)"));
    insert.BindAll(id, static_cast<int64_t>(i), aliases[i]);
    KENNING_RETURN_IF_ERROR(insert.Run());
  }
  return Status::Ok();
}

// `k` with every skill name folded as SkillName folds it (an imported file
// may come from an older kenning, or be written by hand).
StatusOr<Knowledge> FoldSkillNames(Knowledge k) {
  auto fold = [](std::string* name, const char* what, int64_t id) -> Status {
    auto folded = SkillName(*name);
    if (!folded.ok()) {
      return InvalidArgumentError(std::string(what) + " " + std::to_string(id) + ": " +
                                  folded.status().message());
    }
    *name = *std::move(folded);
    return Status::Ok();
  };
  for (Skill& s : k.skills) KENNING_RETURN_IF_ERROR(fold(&s.name, "skill", s.id));
  for (CompetenceStatement& s : k.statements) {
    KENNING_RETURN_IF_ERROR(fold(&s.skill, "the skill of statement", s.id));
  }
  return k;
}

StatusOr<int64_t> CountRows(SqlConnection& db, std::string_view table) {
  return db.QueryInt("SELECT count(*) FROM " + std::string(table));
}

}  // namespace

StatusOr<Skill> SqlStore::CreateSkill(const std::string& name, const std::string& description,
                                      const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  KENNING_ASSIGN_OR_RETURN(std::string folded, SkillName(name));
  Skill skill{0, std::move(folded), description, actor.name, Now()};
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    if (LoadSkill(db, skill.name).ok()) {
      return ConflictError("a skill named '" + skill.name + "' already exists");
    }
    KENNING_ASSIGN_OR_RETURN(skill.id, InsertSkill(db, skill));
    return AppendAuditIn(db, ChangeEntry(actor, "skill.create", "skill", std::to_string(skill.id),
                                         BeforeAfter(nullptr, ToJson(skill))))
        .status();
  }));
  return skill;
}

StatusOr<std::vector<Skill>> SqlStore::ListSkills() {
  return ReadValue([](SqlConnection& db) { return LoadSkills(db); });
}

StatusOr<Skill> SqlStore::GetSkill(const std::string& name) {
  const std::string folded = NormalizeName(name);
  return ReadValue([&](SqlConnection& db) { return LoadSkill(db, folded); });
}

StatusOr<Skill> SqlStore::UpdateSkillSettings(const std::string& name, int64_t expected_version,
                                              const SkillSettings& settings, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  KENNING_RETURN_IF_ERROR(ValidateSkillSettings(settings));
  const std::string folded = NormalizeName(name);
  Skill after;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(Skill before, LoadSkill(db, folded));
    if (before.version != expected_version) {
      return ConflictError("skill '" + before.name + "' has settings version " +
                           std::to_string(before.version) + ", not " +
                           std::to_string(expected_version) + "; read them again and retry");
    }
    after = before;
    after.settings = settings;
    after.version = before.version + 1;
    KENNING_RETURN_IF_ERROR(UpdateSkillRow(db, after));
    return AppendAuditIn(db, ChangeEntry(actor, "skill.settings", "skill", std::to_string(after.id),
                                         BeforeAfter(ToJson(before), ToJson(after))))
        .status();
  }));
  return after;
}

StatusOr<Concept> SqlStore::CreateConcept(const ConceptDraft& raw, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  ConceptDraft draft = CleanDraft(raw);
  Concept created{0, draft.name, draft.phrase, draft.aliases, draft.kind, actor.name, Now()};
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(KnowledgeGraph graph, LoadGraphFrom(db));
    KENNING_RETURN_IF_ERROR(graph.CheckConcept(draft));
    KENNING_ASSIGN_OR_RETURN(created.id, InsertConcept(db, created));
    return AppendAuditIn(db,
                         ChangeEntry(actor, "concept.create", "concept", std::to_string(created.id),
                                     BeforeAfter(nullptr, ToJson(created))))
        .status();
  }));
  return created;
}

StatusOr<Concept> SqlStore::UpdateConcept(int64_t id, const ConceptDraft& raw, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  ConceptDraft draft = CleanDraft(raw);
  Concept updated;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(KnowledgeGraph graph, LoadGraphFrom(db));
    const Concept* before = graph.Get(id);
    if (before == nullptr) return NotFoundError("no concept with id " + std::to_string(id));
    KENNING_RETURN_IF_ERROR(graph.CheckConcept(draft, id));
    updated = *before;
    updated.name = draft.name;
    updated.phrase = draft.phrase;
    updated.aliases = draft.aliases;
    updated.kind = draft.kind;
    KENNING_ASSIGN_OR_RETURN(
        auto stmt, db.Prepare("UPDATE concepts SET name = ?, phrase = ?, kind = ? WHERE id = ?"));
    stmt.BindAll(updated.name, updated.phrase, ConceptKindName(updated.kind), id);
    KENNING_RETURN_IF_ERROR(stmt.Run());
    KENNING_RETURN_IF_ERROR(WriteAliases(db, id, updated.aliases));
    return AppendAuditIn(db, ChangeEntry(actor, "concept.update", "concept", std::to_string(id),
                                         BeforeAfter(ToJson(*before), ToJson(updated))))
        .status();
  }));
  return updated;
}

Status SqlStore::DeleteConcept(int64_t id, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  return Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(Concept before, LoadConcept(db, id));
    KENNING_ASSIGN_OR_RETURN(auto uses,
                             db.Prepare("SELECT count(*) FROM relations WHERE from_id = ?1 OR "
                                        "to_id = ?1"));
    uses.BindAll(id);
    KENNING_ASSIGN_OR_RETURN(bool row, uses.Step());
    if (row && uses.Int(0) > 0) {
      return FailedPreconditionError("concept '" + before.name + "' is used by " +
                                     std::to_string(uses.Int(0)) +
                                     " relation(s); delete those first");
    }
    KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("DELETE FROM concepts WHERE id = ?"));
    stmt.BindAll(id);
    KENNING_RETURN_IF_ERROR(stmt.Run());
    return AppendAuditIn(db, ChangeEntry(actor, "concept.delete", "concept", std::to_string(id),
                                         BeforeAfter(ToJson(before), nullptr)))
        .status();
  });
}

StatusOr<Relation> SqlStore::AddRelation(const RelationDraft& draft, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  Relation created{0, draft.from, draft.to, draft.type, draft.weight, actor.name, Now()};
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(KnowledgeGraph graph, LoadGraphFrom(db));
    KENNING_RETURN_IF_ERROR(graph.CheckRelation(draft));
    KENNING_ASSIGN_OR_RETURN(created.id, InsertRelation(db, created));
    nlohmann::json after = ToJson(created);
    after["from_name"] = graph.Get(draft.from)->name;
    after["to_name"] = graph.Get(draft.to)->name;
    return AppendAuditIn(db, ChangeEntry(actor, "relation.create", "relation",
                                         std::to_string(created.id), BeforeAfter(nullptr, after)))
        .status();
  }));
  return created;
}

Status SqlStore::DeleteRelation(int64_t id, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  return Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(auto relations, LoadRelations(db));
    const Relation* before = nullptr;
    for (const Relation& r : relations) {
      if (r.id == id) before = &r;
    }
    if (before == nullptr) return NotFoundError("no relation with id " + std::to_string(id));
    KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("DELETE FROM relations WHERE id = ?"));
    stmt.BindAll(id);
    KENNING_RETURN_IF_ERROR(stmt.Run());
    return AppendAuditIn(db, ChangeEntry(actor, "relation.delete", "relation", std::to_string(id),
                                         BeforeAfter(ToJson(*before), nullptr)))
        .status();
  });
}

StatusOr<MergeResult> SqlStore::MergeGraph(const std::vector<ConceptDraft>& concepts,
                                           const std::vector<NamedRelation>& relations,
                                           const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  MergeResult result;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    result = {};
    KENNING_ASSIGN_OR_RETURN(KnowledgeGraph graph, LoadGraphFrom(db));
    std::string now = Now();
    nlohmann::json added_concepts = nlohmann::json::array();
    nlohmann::json added_aliases = nlohmann::json::array();
    nlohmann::json added_relations = nlohmann::json::array();
    nlohmann::json left_out = nlohmann::json::array();
    // An alias another concept holds stays with it.
    auto free_aliases = [&](const ConceptDraft& draft, const Concept* self) {
      std::vector<std::string> out;
      for (const std::string& alias : draft.aliases) {
        const Concept* holder = graph.Find(alias);
        const bool repeated = std::any_of(out.begin(), out.end(), [&](const std::string& a) {
          return NormalizeName(a) == NormalizeName(alias);
        });
        if (holder == nullptr && !repeated && NormalizeName(alias) != NormalizeName(draft.name)) {
          out.push_back(alias);
        } else if (holder != nullptr && holder != self) {
          left_out.push_back("alias '" + alias + "' of '" + draft.name + "' is held by '" +
                             holder->name + "'");
        }
      }
      return out;
    };
    // Concepts that exist gain the aliases they lack first, then the graph
    // is read again so that new concepts see them.
    for (const ConceptDraft& raw : concepts) {
      ConceptDraft draft = CleanDraft(raw);
      const Concept* existing = graph.Find(draft.name);
      if (existing == nullptr) continue;
      std::vector<std::string> extra = free_aliases(draft, existing);
      if (extra.empty()) continue;
      std::vector<std::string> aliases = existing->aliases;
      aliases.insert(aliases.end(), extra.begin(), extra.end());
      KENNING_RETURN_IF_ERROR(WriteAliases(db, existing->id, aliases));
      added_aliases.push_back({{"id", existing->id}, {"name", existing->name}, {"aliases", extra}});
      result.aliases_added += static_cast<int64_t>(extra.size());
      KENNING_ASSIGN_OR_RETURN(graph, LoadGraphFrom(db));
    }
    for (const ConceptDraft& raw : concepts) {
      ConceptDraft draft = CleanDraft(raw);
      if (graph.Find(draft.name) != nullptr) continue;
      draft.aliases = free_aliases(draft, nullptr);
      KENNING_RETURN_IF_ERROR(graph.CheckConcept(draft));
      Concept c{0, draft.name, draft.phrase, draft.aliases, draft.kind, actor.name, now};
      KENNING_ASSIGN_OR_RETURN(c.id, InsertConcept(db, c));
      added_concepts.push_back({{"id", c.id}, {"name", c.name}});
      KENNING_RETURN_IF_ERROR(graph.AddConcept(std::move(c)));
    }
    for (const NamedRelation& named : relations) {
      const Concept* from = graph.Find(named.from);
      const Concept* to = graph.Find(named.to);
      if (from == nullptr || to == nullptr) {
        return NotFoundError("no concept named '" + (from == nullptr ? named.from : named.to) +
                             "'; add it before relating it");
      }
      RelationDraft draft{from->id, to->id, named.type, named.weight};
      Status check = graph.CheckRelation(draft);
      if (check.code() == StatusCode::kConflict) continue;  // already present
      if (check.code() == StatusCode::kInvalidArgument && from != to) {
        left_out.push_back(check.message());  // a cycle with edges already there
        continue;
      }
      if (from == to) continue;  // two names of one concept
      KENNING_RETURN_IF_ERROR(check);
      Relation r{0, draft.from, draft.to, draft.type, draft.weight, actor.name, now};
      KENNING_ASSIGN_OR_RETURN(r.id, InsertRelation(db, r));
      added_relations.push_back({{"id", r.id},
                                 {"from", from->name},
                                 {"type", RelationTypeName(r.type)},
                                 {"to", to->name}});
      KENNING_RETURN_IF_ERROR(graph.AddRelation(std::move(r)));
    }
    result.concepts_added = static_cast<int64_t>(added_concepts.size());
    result.relations_added = static_cast<int64_t>(added_relations.size());
    result.left_out = static_cast<int64_t>(left_out.size());
    if (result.concepts_added == 0 && result.relations_added == 0 && result.aliases_added == 0) {
      return Status::Ok();
    }
    nlohmann::json details = {{"concepts", added_concepts},
                              {"aliases", added_aliases},
                              {"relations", added_relations},
                              {"left_out", left_out}};
    return AppendAuditIn(db, ChangeEntry(actor, "graph.merge", "knowledge", "", DumpJson(details)))
        .status();
  }));
  return result;
}

namespace {

// The ids of one section of a knowledge file: the store keeps them as they
// are (statement history and edits refer to them), so each is at least 1 (0
// would make the store pick a new one) and none repeats.
template <typename Row>
Status CheckImportIds(const std::vector<Row>& rows, const std::string& what) {
  std::unordered_set<int64_t> seen;
  for (const Row& row : rows) {
    if (row.id < 1) {
      return InvalidArgumentError("the knowledge to import has a " + what + " with id " +
                                  std::to_string(row.id) + "; " + what +
                                  " ids start at 1, so number them from 1 and import again");
    }
    if (!seen.insert(row.id).second) {
      return InvalidArgumentError("the knowledge to import has two " + what + "s with id " +
                                  std::to_string(row.id) + "; give each its own id");
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<KnowledgeGraph> SqlStore::LoadGraph() {
  return ReadValue([](SqlConnection& db) { return LoadGraphFrom(db); });
}

StatusOr<Knowledge> SqlStore::ExportKnowledge() {
  Knowledge k;
  KENNING_RETURN_IF_ERROR(Read([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(k.skills, LoadSkills(db));
    KENNING_ASSIGN_OR_RETURN(k.concepts, LoadConcepts(db));
    KENNING_ASSIGN_OR_RETURN(k.relations, LoadRelations(db));
    KENNING_ASSIGN_OR_RETURN(k.statements, LoadStatements(db, {"", true}));
    return Status::Ok();
  }));
  return k;
}

Status SqlStore::ImportKnowledge(const Knowledge& given, ImportMode mode, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  KENNING_ASSIGN_OR_RETURN(const Knowledge k, FoldSkillNames(given));
  auto graph = KnowledgeGraph::Build(k.concepts, k.relations);
  if (!graph.ok())
    return InvalidArgumentError("the knowledge to import " + graph.status().message());
  KENNING_RETURN_IF_ERROR(CheckImportIds(k.skills, "skill"));
  KENNING_RETURN_IF_ERROR(CheckImportIds(k.relations, "relation"));
  KENNING_RETURN_IF_ERROR(CheckImportIds(k.statements, "statement"));
  for (const CompetenceStatement& s : k.statements) {
    if (s.version < 1 || NormalizeName(s.concept_text).empty() || s.skill.empty()) {
      return InvalidArgumentError("statement " + std::to_string(s.id) +
                                  " needs a concept, a skill and a version >= 1");
    }
  }
  return Write([&](SqlConnection& db) -> Status {
    nlohmann::json before;
    for (const char* table : {"skills", "concepts", "relations", "statements"}) {
      KENNING_ASSIGN_OR_RETURN(before[table], CountRows(db, table));
    }
    if (mode == ImportMode::kIntoEmpty &&
        (before["concepts"] != 0 || before["relations"] != 0 || before["statements"] != 0)) {
      return FailedPreconditionError(
          "the store already holds knowledge; import with replace (--replace) to overwrite it");
    }
    KENNING_RETURN_IF_ERROR(
        db.Exec("DELETE FROM relations; DELETE FROM concept_aliases; DELETE FROM concepts; "
                "DELETE FROM statement_history; DELETE FROM statements; DELETE FROM skills"));
    bool has_default = false;
    for (const Skill& s : k.skills) {
      KENNING_RETURN_IF_ERROR(InsertSkill(db, s).status());
      has_default = has_default || NormalizeName(s.name) == kDefaultSkill;
    }
    if (!has_default) {
      KENNING_RETURN_IF_ERROR(InsertSkill(db, {0, kDefaultSkill, "", actor.name, Now()}).status());
    }
    for (const CompetenceStatement& s : k.statements) {  // skills the file forgot to list
      if (!LoadSkill(db, s.skill).ok()) {
        KENNING_RETURN_IF_ERROR(InsertSkill(db, {0, s.skill, "", actor.name, Now()}).status());
      }
    }
    for (const Concept& c : k.concepts) KENNING_RETURN_IF_ERROR(InsertConcept(db, c).status());
    for (const Relation& r : k.relations) KENNING_RETURN_IF_ERROR(InsertRelation(db, r).status());
    for (const CompetenceStatement& s : k.statements) {
      KENNING_RETURN_IF_ERROR(InsertStatement(db, s).status());
      KENNING_RETURN_IF_ERROR(InsertStatementHistory(db, s, "import"));
    }
    nlohmann::json after = {{"skills", k.skills.size()},
                            {"concepts", k.concepts.size()},
                            {"relations", k.relations.size()},
                            {"statements", k.statements.size()}};
    nlohmann::json details = {{"mode", mode == ImportMode::kReplace ? "replace" : "into_empty"},
                              {"before", before},
                              {"after", after}};
    return AppendAuditIn(db,
                         ChangeEntry(actor, "knowledge.import", "knowledge", "", DumpJson(details)))
        .status();
  });
}

}  // namespace kenning::ontology
