// SqlStore: CA-zero memory (experiences), observations and feedback prompts.

#include <cmath>

#include "ontology/json_mapping.h"
#include "ontology/sql_rows.h"
#include "ontology/sql_store.h"

namespace kenning::ontology {
namespace {

// The active experiences matching `where` (one `?`, bound to `value`), by id.
template <typename Value>
StatusOr<std::vector<MemoryExperience>> ActiveExperiences(SqlConnection& db, std::string_view where,
                                                          const Value& value) {
  KENNING_ASSIGN_OR_RETURN(
      auto stmt,
      db.Prepare("SELECT id, skill, dim, embedder, embedding, competent, source, prompt_id, "
                 "batch, robot, session, created_by, created_at FROM memory_experiences WHERE " +
                 std::string(where) + " AND retracted_at IS NULL ORDER BY id"));
  stmt.BindAll(value);
  std::vector<MemoryExperience> out;
  KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
    MemoryExperience e;
    e.id = stmt.Int(0);
    e.skill = stmt.Text(1);
    e.embedder = stmt.Text(3);
    KENNING_ASSIGN_OR_RETURN(e.embedding, stmt.Floats(4, stmt.Int(2)));
    e.competent = stmt.Int(5) != 0;
    KENNING_ASSIGN_OR_RETURN(e.source, ParseExperienceSource(stmt.Text(6)));
    e.prompt_id = stmt.OptionalInt(7);
    e.batch = stmt.Text(8);
    e.robot = stmt.Text(9);
    e.session = stmt.Text(10);
    e.created_by = stmt.Text(11);
    e.created_at = stmt.Text(12);
    out.push_back(std::move(e));
    return Status::Ok();
  }));
  return out;
}

using nlohmann::json;

Status CheckEmbedding(const std::vector<float>& embedding, std::string_view what) {
  if (embedding.empty()) return InvalidArgumentError(std::string(what) + " has no embedding");
  for (float v : embedding) {
    if (!std::isfinite(v)) {
      return InvalidArgumentError(std::string(what) +
                                  " embedding contains NaN or infinity; send finite values");
    }
  }
  return Status::Ok();
}

std::string SkillOr(const std::string& skill) {
  std::string key = NormalizeName(skill);
  return key.empty() ? std::string(kDefaultSkill) : key;
}

StatusOr<int64_t> InsertExperience(SqlConnection& db, const ExperienceDraft& d,
                                   const std::string& created_by, const std::string& now) {
  KENNING_ASSIGN_OR_RETURN(
      auto stmt,
      db.Prepare("INSERT INTO memory_experiences (skill, dim, embedder, embedding, competent, "
                 "source, prompt_id, batch, robot, session, created_by, created_at) VALUES "
                 "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id"));
  stmt.BindAll(SkillOr(d.skill), static_cast<int64_t>(d.embedding.size()), d.embedder,
               FloatBlob(d.embedding), d.competent, ExperienceSourceName(d.source), d.prompt_id,
               d.batch, d.robot, d.session, created_by, now);
  return stmt.RunReturningId();
}

json ExperienceSummary(const ExperienceDraft& d) {
  return {{"skill", SkillOr(d.skill)},
          {"competent", d.competent},
          {"source", ExperienceSourceName(d.source)},
          {"prompt_id", d.prompt_id ? json(*d.prompt_id) : json(nullptr)},
          {"batch", d.batch},
          {"robot", d.robot},
          {"session", d.session},
          {"dim", d.embedding.size()},
          {"embedder", d.embedder}};
}

constexpr std::string_view kPromptColumns =
    "id, status, robot, skill, session, dim, embedder, p_known, context, answer, comment, "
    "answered_by, answered_at, experience_id, created_at";

StatusOr<FeedbackPrompt> PromptFromRow(const SqlQuery& row, bool with_blobs) {
  FeedbackPrompt p;
  p.id = row.Int(0);
  KENNING_ASSIGN_OR_RETURN(p.status, ParsePromptStatus(row.Text(1)));
  p.robot = row.Text(2);
  p.skill = row.Text(3);
  p.session = row.Text(4);
  int64_t dim = row.Int(5);
  p.embedder = row.Text(6);
  p.p_known = row.Double(7);
  p.context_json = row.Text(8);
  if (auto answer = row.OptionalInt(9)) p.answer = *answer != 0;
  p.comment = row.Text(10);
  p.answered_by = row.Text(11);
  p.answered_at = row.Text(12);
  p.experience_id = row.OptionalInt(13);
  p.created_at = row.Text(14);
  if (with_blobs) {
    p.thumbnail_jpeg = row.Blob(15);
    KENNING_ASSIGN_OR_RETURN(p.embedding, row.Floats(16, dim));
  }
  return p;
}

StatusOr<FeedbackPrompt> LoadPrompt(SqlConnection& db, int64_t id) {
  KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("SELECT " + std::string(kPromptColumns) +
                                                 ", thumbnail_jpeg, embedding FROM "
                                                 "feedback_prompts WHERE id = ?"));
  stmt.BindAll(id);
  KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
  if (!row) return NotFoundError("no feedback prompt with id " + std::to_string(id));
  return PromptFromRow(stmt, true);
}

// Removes and returns, by id, the observations that joined `p`, and the rows
// of its robot, session and skill that name no prompt (schema version 2).
StatusOr<std::vector<Observation>> TakePromptObservations(SqlConnection& db,
                                                          const FeedbackPrompt& p) {
  constexpr std::string_view kOwn =
      " FROM observations WHERE prompt_id = ?1 OR (prompt_id IS NULL AND robot = ?2 AND "
      "session = ?3 AND skill = ?4)";
  KENNING_ASSIGN_OR_RETURN(auto stmt,
                           db.Prepare("SELECT id, robot, session, skill, dim, embedder, embedding, "
                                      "assessment_id, observed_at, prompt_id" +
                                      std::string(kOwn) + " ORDER BY id"));
  stmt.BindAll(p.id, p.robot, p.session, p.skill);
  std::vector<Observation> out;
  KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
    Observation o;
    o.id = stmt.Int(0);
    o.robot = stmt.Text(1);
    o.session = stmt.Text(2);
    o.skill = stmt.Text(3);
    KENNING_ASSIGN_OR_RETURN(o.embedding, stmt.Floats(6, stmt.Int(4)));
    o.embedder = stmt.Text(5);
    o.assessment_id = stmt.Text(7);
    o.observed_at = stmt.Text(8);
    o.prompt_id = stmt.OptionalInt(9);
    out.push_back(std::move(o));
    return Status::Ok();
  }));
  if (out.empty()) return out;
  KENNING_ASSIGN_OR_RETURN(auto del, db.Prepare("DELETE" + std::string(kOwn)));
  del.BindAll(p.id, p.robot, p.session, p.skill);
  KENNING_RETURN_IF_ERROR(del.Run());
  return out;
}

}  // namespace

StatusOr<int64_t> SqlStore::AddExperience(const ExperienceDraft& draft, const Actor& actor) {
  KENNING_ASSIGN_OR_RETURN(auto ids, AddExperiences({draft}, actor));
  return ids.front();
}

StatusOr<std::vector<int64_t>> SqlStore::AddExperiences(const std::vector<ExperienceDraft>& drafts,
                                                        const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  if (drafts.empty()) return InvalidArgumentError("no experiences to add");
  for (const ExperienceDraft& d : drafts) {
    KENNING_RETURN_IF_ERROR(CheckEmbedding(d.embedding, "an experience"));
  }
  std::vector<int64_t> ids;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    std::string now = Now();
    for (const ExperienceDraft& d : drafts) {
      KENNING_ASSIGN_OR_RETURN(int64_t id, InsertExperience(db, d, actor.name, now));
      ids.push_back(id);
    }
    json details = ExperienceSummary(drafts.front());
    details["count"] = drafts.size();
    details["ids"] = ids;
    std::string first = std::to_string(ids.front());
    return AppendAuditIn(db,
                         ChangeEntry(actor, drafts.size() == 1 ? "memory.add" : "memory.add_batch",
                                     "experience", first, DumpJson(details)))
        .status();
  }));
  return ids;
}

StatusOr<std::vector<MemoryExperience>> SqlStore::ListExperiences(const std::string& skill) {
  return ReadValue([&](SqlConnection& db) {
    return ActiveExperiences(db, "skill = ?", std::string(SkillOr(skill)));
  });
}

StatusOr<std::vector<MemoryExperience>> SqlStore::ListPromptExperiences(int64_t prompt_id) {
  return ReadValue(
      [&](SqlConnection& db) { return ActiveExperiences(db, "prompt_id = ?", prompt_id); });
}

StatusOr<int64_t> SqlStore::RetractBatch(const std::string& batch, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  if (batch.empty()) return InvalidArgumentError("name the propagation batch to retract");
  int64_t count = 0;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(
        auto stmt, db.Prepare("UPDATE memory_experiences SET retracted_at = ? WHERE batch = ? "
                              "AND source = 'propagated' AND retracted_at IS NULL"));
    stmt.BindAll(Now(), batch);
    KENNING_RETURN_IF_ERROR(stmt.Run());
    count = db.Changes();
    if (count == 0) {
      return NotFoundError("no active propagated experiences in batch '" + batch + "'");
    }
    return AppendAuditIn(db, ChangeEntry(actor, "memory.retract_batch", "batch", batch,
                                         DumpJson({{"retracted", count}})))
        .status();
  }));
  return count;
}

StatusOr<int64_t> SqlStore::InsertObservation(SqlConnection& db, const ObservationDraft& d,
                                              const Actor& actor) {
  KENNING_ASSIGN_OR_RETURN(auto status,
                           db.PrepareCached("SELECT status FROM feedback_prompts WHERE id = ?"));
  status.BindAll(d.prompt_id);
  KENNING_ASSIGN_OR_RETURN(bool found, status.Step());
  if (!found) {
    return NotFoundError("an observation must join a pending prompt; there is no prompt " +
                         std::to_string(d.prompt_id));
  }
  if (status.Text(0) != PromptStatusName(PromptStatus::kPending)) {
    return FailedPreconditionError("prompt " + std::to_string(d.prompt_id) +
                                   " was answered; the frame needs a prompt of its own");
  }
  KENNING_ASSIGN_OR_RETURN(
      auto stmt, db.PrepareCached("INSERT INTO observations (robot, session, skill, dim, embedder, "
                                  "embedding, assessment_id, observed_at, prompt_id) VALUES (?, ?, "
                                  "?, ?, ?, ?, ?, ?, ?) RETURNING id"));
  stmt.BindAll(d.robot, d.session, SkillOr(d.skill), static_cast<int64_t>(d.embedding.size()),
               d.embedder, FloatBlob(d.embedding), d.assessment_id, Now(), d.prompt_id);
  KENNING_ASSIGN_OR_RETURN(int64_t id, stmt.RunReturningId());
  json details = {{"robot", d.robot},          {"session", d.session},
                  {"skill", SkillOr(d.skill)}, {"assessment_id", d.assessment_id},
                  {"prompt_id", d.prompt_id},  {"dim", d.embedding.size()}};
  KENNING_RETURN_IF_ERROR(AppendAuditIn(db, ChangeEntry(actor, "observation.add", "observation",
                                                        std::to_string(id), DumpJson(details)))
                              .status());
  return id;
}

StatusOr<int64_t> SqlStore::AddObservation(const ObservationDraft& d, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  KENNING_RETURN_IF_ERROR(CheckEmbedding(d.embedding, "an observation"));
  int64_t id = 0;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(id, InsertObservation(db, d, actor));
    return Status::Ok();
  }));
  return id;
}

Status SqlStore::QueueObservation(ObservationDraft draft, Actor actor,
                                  std::function<void(const Status&)> done) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  KENNING_RETURN_IF_ERROR(CheckEmbedding(draft.embedding, "an observation"));
  return QueueWrite([this, d = std::move(draft), a = std::move(actor)](
                        SqlConnection& db) { return InsertObservation(db, d, a).status(); },
                    std::move(done));
}

StatusOr<FeedbackPrompt> SqlStore::CreatePrompt(const PromptDraft& d, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  KENNING_RETURN_IF_ERROR(CheckEmbedding(d.embedding, "a feedback prompt"));
  if (!(d.p_known >= 0.0 && d.p_known <= 1.0)) {
    return InvalidArgumentError("p_known must be in [0, 1]");
  }
  auto context = ParseJson(d.context_json, "the prompt context");
  if (!context.ok() || !context->is_object()) {
    return InvalidArgumentError("the prompt context must be a JSON object");
  }
  int64_t id = 0;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(
        auto stmt,
        db.Prepare("INSERT INTO feedback_prompts (status, robot, skill, session, "
                   "thumbnail_jpeg, dim, embedder, embedding, p_known, context, "
                   "created_at) VALUES ('pending', ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id"));
    stmt.BindAll(d.robot, SkillOr(d.skill), d.session,
                 BlobRef{d.thumbnail_jpeg.data(), d.thumbnail_jpeg.size()},
                 static_cast<int64_t>(d.embedding.size()), d.embedder, FloatBlob(d.embedding),
                 d.p_known, d.context_json, Now());
    KENNING_ASSIGN_OR_RETURN(id, stmt.RunReturningId());
    json details = {{"robot", d.robot},          {"skill", SkillOr(d.skill)},
                    {"session", d.session},      {"p_known", d.p_known},
                    {"dim", d.embedding.size()}, {"thumbnail_bytes", d.thumbnail_jpeg.size()}};
    return AppendAuditIn(db, ChangeEntry(actor, "prompt.create", "prompt", std::to_string(id),
                                         DumpJson(details)))
        .status();
  }));
  return GetPrompt(id);
}

StatusOr<FeedbackPrompt> SqlStore::GetPrompt(int64_t id) {
  return ReadValue([&](SqlConnection& db) { return LoadPrompt(db, id); });
}

StatusOr<std::vector<FeedbackPrompt>> SqlStore::ListPrompts(const PromptFilter& filter) {
  std::string sql = "SELECT " + std::string(kPromptColumns);
  if (filter.with_blobs) sql += ", thumbnail_jpeg, embedding";
  sql +=
      " FROM feedback_prompts WHERE (?1 = '' OR status = ?1) AND (?2 = '' OR robot = ?2) AND "
      "(?3 = '' OR skill = ?3) ORDER BY id DESC LIMIT ?4";
  std::vector<FeedbackPrompt> out;
  KENNING_RETURN_IF_ERROR(Read([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare(sql));
    stmt.BindAll(filter.status ? PromptStatusName(*filter.status) : std::string_view(),
                 filter.robot, filter.skill.empty() ? "" : SkillOr(filter.skill), filter.limit);
    KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
      KENNING_ASSIGN_OR_RETURN(auto p, PromptFromRow(stmt, filter.with_blobs));
      out.push_back(std::move(p));
      return Status::Ok();
    }));
    return Status::Ok();
  }));
  return out;
}

StatusOr<int64_t> SqlStore::CountPrompts(PromptStatus status) {
  return ReadValue([status](SqlConnection& db) -> StatusOr<int64_t> {
    KENNING_ASSIGN_OR_RETURN(auto stmt,
                             db.Prepare("SELECT count(*) FROM feedback_prompts WHERE status = ?"));
    stmt.BindAll(PromptStatusName(status));
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row) return InternalError("count(*) returned no row");
    return stmt.Int(0);
  });
}

StatusOr<AnsweredPrompt> SqlStore::AnswerPrompt(int64_t id, const PromptAnswer& answer,
                                                const PropagateAnswer& propagate,
                                                const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  AnsweredPrompt out;
  AuditEntry failure = ChangeEntry(actor, "prompt.answer", "prompt", std::to_string(id), "");
  KENNING_RETURN_IF_ERROR(Write(
      [&](SqlConnection& db) -> Status {
        FeedbackPrompt& p = out.prompt;
        KENNING_ASSIGN_OR_RETURN(p, LoadPrompt(db, id));
        if (p.status == PromptStatus::kAnswered) {
          return ConflictError("prompt " + std::to_string(id) + " was already answered by " +
                               p.answered_by + " at " + p.answered_at + " (" +
                               (p.answer.value_or(false) ? "competent" : "not competent") +
                               "); reload the prompt list");
        }
        std::string now = Now();
        ExperienceDraft e{
            p.skill, p.embedding, p.embedder, answer.competent, ExperienceSource::kHuman,
            id,      "",          p.robot,    p.session};
        KENNING_ASSIGN_OR_RETURN(int64_t experience_id, InsertExperience(db, e, actor.name, now));
        KENNING_ASSIGN_OR_RETURN(
            auto stmt, db.Prepare("UPDATE feedback_prompts SET status = 'answered', answer = ?, "
                                  "comment = ?, answered_by = ?, answered_at = ?, "
                                  "experience_id = ? WHERE id = ? AND status = 'pending'"));
        stmt.BindAll(answer.competent, answer.comment, actor.name, now, experience_id, id);
        KENNING_RETURN_IF_ERROR(stmt.Run());
        p.status = PromptStatus::kAnswered;
        p.answer = answer.competent;
        p.comment = answer.comment;
        p.answered_by = actor.name;
        p.answered_at = now;
        p.experience_id = experience_id;

        KENNING_ASSIGN_OR_RETURN(std::vector<Observation> observations,
                                 TakePromptObservations(db, p));
        for (const Observation& o : observations) out.observations.push_back(o.id);
        std::vector<ExperienceDraft> drafts;
        if (propagate) {
          KENNING_ASSIGN_OR_RETURN(drafts, propagate(p, observations));
        }
        for (const ExperienceDraft& d : drafts) {
          KENNING_RETURN_IF_ERROR(CheckEmbedding(d.embedding, "a propagated experience"));
          KENNING_ASSIGN_OR_RETURN(int64_t propagated, InsertExperience(db, d, actor.name, now));
          out.propagated.push_back(propagated);
        }
        json details = {{"robot", p.robot},
                        {"skill", p.skill},
                        {"session", p.session},
                        {"competent", answer.competent},
                        {"comment", answer.comment},
                        {"experience_id", experience_id},
                        {"p_known", p.p_known},
                        {"observations", out.observations.size()},
                        {"propagated", out.propagated}};
        return AppendAuditIn(db, ChangeEntry(actor, "prompt.answer", "prompt", std::to_string(id),
                                             DumpJson(details)))
            .status();
      },
      &failure));
  return out;
}

StatusOr<RetractedAnswer> SqlStore::RetractAnswer(int64_t id, const std::string& reason,
                                                  const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  RetractedAnswer out;
  AuditEntry failure = ChangeEntry(actor, "prompt.retract", "prompt", std::to_string(id), "");
  KENNING_RETURN_IF_ERROR(Write(
      [&](SqlConnection& db) -> Status {
        KENNING_ASSIGN_OR_RETURN(out.before, LoadPrompt(db, id));
        const FeedbackPrompt& p = out.before;
        if (p.status != PromptStatus::kAnswered) {
          return FailedPreconditionError("prompt " + std::to_string(id) +
                                         " is pending: there is no answer to retract");
        }
        const std::string now = Now();
        // The answer's experiences, the human one first, then the propagated
        // frames in the order they were learned; those join the prompt again.
        const std::string answers =
            " WHERE prompt_id = ?1 AND retracted_at IS NULL AND source IN ('human', 'propagated')";
        KENNING_ASSIGN_OR_RETURN(auto rows,
                                 db.Prepare("SELECT id FROM memory_experiences" + answers +
                                            " ORDER BY source = 'propagated', id"));
        rows.BindAll(id);
        KENNING_RETURN_IF_ERROR(rows.ForEachRow([&]() -> Status {
          out.retracted.push_back(rows.Int(0));
          return Status::Ok();
        }));
        KENNING_ASSIGN_OR_RETURN(
            auto rejoin,
            db.Prepare("INSERT INTO observations (robot, session, skill, dim, embedder, embedding, "
                       "assessment_id, observed_at, prompt_id) SELECT robot, session, skill, dim, "
                       "embedder, embedding, '', created_at, prompt_id FROM memory_experiences" +
                       answers + " AND source = 'propagated' ORDER BY id"));
        rejoin.BindAll(id);
        KENNING_RETURN_IF_ERROR(rejoin.Run());
        out.rejoined = db.Changes();
        KENNING_ASSIGN_OR_RETURN(
            auto retract, db.Prepare("UPDATE memory_experiences SET retracted_at = ?2" + answers));
        retract.BindAll(id, now);
        KENNING_RETURN_IF_ERROR(retract.Run());
        KENNING_ASSIGN_OR_RETURN(
            auto reopen, db.Prepare("UPDATE feedback_prompts SET status = 'pending', answer = "
                                    "NULL, comment = '', answered_by = '', answered_at = '', "
                                    "experience_id = NULL WHERE id = ? AND status = 'answered'"));
        reopen.BindAll(id);
        KENNING_RETURN_IF_ERROR(reopen.Run());
        KENNING_ASSIGN_OR_RETURN(out.prompt, LoadPrompt(db, id));
        json details = {
            {"robot", p.robot},
            {"skill", p.skill},
            {"session", p.session},
            {"reason", reason},
            {"before",
             {{"status", "answered"},
              {"competent", p.answer.value_or(false)},
              {"comment", p.comment},
              {"answered_by", p.answered_by},
              {"answered_at", p.answered_at},
              {"experience_id", p.experience_id ? json(*p.experience_id) : json(nullptr)}}},
            {"after", {{"status", "pending"}}},
            {"retracted", out.retracted},
            {"observations", out.rejoined}};
        return AppendAuditIn(db, ChangeEntry(actor, "prompt.retract", "prompt", std::to_string(id),
                                             DumpJson(details)))
            .status();
      },
      &failure));
  return out;
}

}  // namespace kenning::ontology
