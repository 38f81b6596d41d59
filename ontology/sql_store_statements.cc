// SqlStore: competence statements with optimistic concurrency and history.

#include "ontology/json_mapping.h"
#include "ontology/sql_rows.h"
#include "ontology/sql_store.h"

namespace kenning::ontology {
namespace {

Status CheckDraft(const StatementDraft& draft) {
  if (NormalizeName(draft.concept_text).empty()) {
    return InvalidArgumentError("a statement needs a concept, e.g. 'nature'");
  }
  if (draft.weight && !(*draft.weight >= 0.0 && *draft.weight <= 1.0)) {
    return InvalidArgumentError("statement weight must be in [0, 1]");
  }
  if (!NormalizeName(draft.skill).empty()) return SkillName(draft.skill).status();
  return Status::Ok();
}

std::string SkillOf(const StatementDraft& draft) {
  std::string skill = NormalizeName(draft.skill);
  return skill.empty() ? std::string(kDefaultSkill) : skill;
}

void ApplyDraft(const StatementDraft& draft, CompetenceStatement* s) {
  s->polarity = draft.polarity;
  s->concept_text = NormalizeName(draft.concept_text);
  s->skill = SkillOf(draft);
  s->weight = draft.weight;
  s->note = draft.note;
  s->source_text = draft.source_text;
}

// Creates the skill when it does not exist yet (audited in the same transaction).
Status EnsureSkill(SqlConnection& db, const std::string& name, const Actor& actor,
                   const std::string& now,
                   const std::function<StatusOr<int64_t>(const AuditEntry&)>& audit) {
  if (LoadSkill(db, name).ok()) return Status::Ok();
  Skill skill{0, name, "", actor.name, now};
  KENNING_ASSIGN_OR_RETURN(skill.id, InsertSkill(db, skill));
  return audit(ChangeEntry(actor, "skill.create", "skill", std::to_string(skill.id),
                           BeforeAfter(nullptr, ToJson(skill))))
      .status();
}

// The current row of an edit target, checked against the version the editor saw.
StatusOr<CompetenceStatement> LoadForEdit(SqlConnection& db, int64_t id, int64_t expected_version) {
  KENNING_ASSIGN_OR_RETURN(CompetenceStatement current, LoadStatement(db, id));
  if (current.version != expected_version) {
    return ConflictError("statement " + std::to_string(id) + " is at version " +
                         std::to_string(current.version) + ", not " +
                         std::to_string(expected_version) +
                         " (someone changed it meanwhile); re-read it and retry");
  }
  if (current.deleted) {
    return FailedPreconditionError("statement " + std::to_string(id) +
                                   " was deleted; create a new statement instead");
  }
  return current;
}

Status WriteVersion(SqlConnection& db, const CompetenceStatement& s, int64_t previous_version) {
  KENNING_ASSIGN_OR_RETURN(
      auto stmt,
      db.Prepare("UPDATE statements SET polarity = ?, concept_text = ?, skill = ?, weight = ?, "
                 "note = ?, source_text = ?, updated_by = ?, updated_at = ?, version = ?, "
                 "deleted = ? WHERE id = ? AND version = ?"));
  stmt.BindAll(PolarityName(s.polarity), s.concept_text, s.skill, s.weight, s.note, s.source_text,
               s.updated_by, s.updated_at, s.version, s.deleted, s.id, previous_version);
  KENNING_RETURN_IF_ERROR(stmt.Run());
  if (db.Changes() != 1) return ConflictError("statement " + std::to_string(s.id) + " changed");
  return InsertStatementHistory(db, s, s.deleted ? "delete" : "update");
}

}  // namespace

StatusOr<CompetenceStatement> SqlStore::CreateStatement(const StatementDraft& draft,
                                                        const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  KENNING_RETURN_IF_ERROR(CheckDraft(draft));
  CompetenceStatement s;
  ApplyDraft(draft, &s);
  s.author = s.updated_by = actor.name;
  s.created_at = s.updated_at = Now();
  s.version = 1;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    auto audit = [&](const AuditEntry& e) { return AppendAuditIn(db, e); };
    KENNING_RETURN_IF_ERROR(EnsureSkill(db, s.skill, actor, s.created_at, audit));
    KENNING_ASSIGN_OR_RETURN(s.id, InsertStatement(db, s));
    KENNING_RETURN_IF_ERROR(InsertStatementHistory(db, s, "create"));
    return audit(ChangeEntry(actor, "statement.create", "statement", std::to_string(s.id),
                             BeforeAfter(nullptr, ToJson(s))))
        .status();
  }));
  return s;
}

StatusOr<CompetenceStatement> SqlStore::GetStatement(int64_t id) {
  return ReadValue([&](SqlConnection& db) { return LoadStatement(db, id); });
}

StatusOr<std::vector<CompetenceStatement>> SqlStore::ListStatements(const StatementFilter& filter) {
  return ReadValue([&](SqlConnection& db) { return LoadStatements(db, filter); });
}

StatusOr<CompetenceStatement> SqlStore::EditStatement(
    int64_t id, int64_t expected_version, const std::string& action,
    const std::function<void(CompetenceStatement&)>& change, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  CompetenceStatement after;
  AuditEntry failure = ChangeEntry(actor, action, "statement", std::to_string(id), "");
  KENNING_RETURN_IF_ERROR(Write(
      [&](SqlConnection& db) -> Status {
        KENNING_ASSIGN_OR_RETURN(CompetenceStatement before, LoadForEdit(db, id, expected_version));
        after = before;
        change(after);
        after.updated_by = actor.name;
        after.updated_at = Now();
        after.version = before.version + 1;
        auto audit = [&](const AuditEntry& e) { return AppendAuditIn(db, e); };
        KENNING_RETURN_IF_ERROR(EnsureSkill(db, after.skill, actor, after.updated_at, audit));
        KENNING_RETURN_IF_ERROR(WriteVersion(db, after, before.version));
        return audit(ChangeEntry(actor, action, "statement", std::to_string(id),
                                 BeforeAfter(ToJson(before), ToJson(after))))
            .status();
      },
      &failure));
  return after;
}

StatusOr<CompetenceStatement> SqlStore::UpdateStatement(int64_t id, int64_t expected_version,
                                                        const StatementDraft& draft,
                                                        const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckDraft(draft));
  return EditStatement(
      id, expected_version, "statement.update",
      [&](CompetenceStatement& s) { ApplyDraft(draft, &s); }, actor);
}

StatusOr<CompetenceStatement> SqlStore::DeleteStatement(int64_t id, int64_t expected_version,
                                                        const Actor& actor) {
  return EditStatement(
      id, expected_version, "statement.delete", [](CompetenceStatement& s) { s.deleted = true; },
      actor);
}

StatusOr<std::vector<CompetenceStatement>> SqlStore::StatementHistory(int64_t id) {
  return ReadValue([&](SqlConnection& db) { return LoadStatementHistory(db, id); });
}

}  // namespace kenning::ontology
