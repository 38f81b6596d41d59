// SqlStore: API tokens, reference sets and calibration reports.

#include <unordered_set>

#include "ontology/json_mapping.h"
#include "ontology/sql_rows.h"
#include "ontology/sql_store.h"

namespace kenning::ontology {
namespace {

using nlohmann::json;

constexpr std::string_view kTokenColumns =
    "id, name, role, created_by, created_at, expires_at, revoked_at";

StatusOr<ApiToken> TokenFromRow(const SqlQuery& row) {
  ApiToken t;
  t.id = row.Int(0);
  t.name = row.Text(1);
  KENNING_ASSIGN_OR_RETURN(t.role, ParseRole(row.Text(2)));
  t.created_by = row.Text(3);
  t.created_at = row.Text(4);
  t.expires_at = row.Text(5);
  t.revoked_at = row.Text(6);
  return t;
}

Status CheckReferenceSet(const ReferenceSetRecord& set) {
  if (set.visual_dim <= 0) return InvalidArgumentError("a reference set needs visual_dim > 0");
  if (set.environments.empty()) return InvalidArgumentError("a reference set needs environments");
  std::unordered_set<std::string> names;
  for (const ReferenceEnvironmentRecord& e : set.environments) {
    std::string key = NormalizeName(e.name);
    if (key.empty()) return InvalidArgumentError("a reference environment has no name");
    if (!names.insert(key).second) {
      return InvalidArgumentError("reference environment '" + e.name + "' appears twice");
    }
    if (e.image_count <= 0 ||
        e.visual.size() != static_cast<size_t>(e.image_count * set.visual_dim)) {
      return InvalidArgumentError("reference environment '" + e.name + "' has " +
                                  std::to_string(e.visual.size()) + " visual values, expected " +
                                  std::to_string(e.image_count) + " images x " +
                                  std::to_string(set.visual_dim));
    }
    if (!e.semantic.empty() && e.semantic.size() != static_cast<size_t>(set.semantic_dim)) {
      return InvalidArgumentError("reference environment '" + e.name +
                                  "' has a semantic embedding of the wrong dimension");
    }
    if (!e.image_ids.empty() && e.image_ids.size() != static_cast<size_t>(e.image_count)) {
      return InvalidArgumentError("reference environment '" + e.name +
                                  "' lists a different number of image ids than images");
    }
  }
  return Status::Ok();
}

// Makes every environment of the set a concept of kind reference.
Status MarkReferenceConcepts(SqlConnection& db, const ReferenceSetRecord& set,
                             const std::string& author, const std::string& now) {
  KENNING_ASSIGN_OR_RETURN(KnowledgeGraph graph, LoadGraphFrom(db));
  for (const ReferenceEnvironmentRecord& e : set.environments) {
    if (const Concept* existing = graph.Find(e.name)) {
      KENNING_ASSIGN_OR_RETURN(auto stmt,
                               db.Prepare("UPDATE concepts SET kind = 'reference' WHERE id = ?"));
      stmt.BindAll(existing->id);
      KENNING_RETURN_IF_ERROR(stmt.Run());
    } else {
      Concept c{0,      e.name, e.phrase.empty() ? e.name : e.phrase, {}, ConceptKind::kReference,
                author, now};
      KENNING_ASSIGN_OR_RETURN(c.id, InsertConcept(db, c));
      KENNING_RETURN_IF_ERROR(graph.AddConcept(c));
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<NewToken> SqlStore::CreateToken(const std::string& name, Role role,
                                         const std::string& expires_at, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  if (NormalizeName(name).empty()) return InvalidArgumentError("a token needs a name");
  NewToken out;
  out.token.name = name;
  out.token.role = role;
  out.token.created_by = actor.name;
  out.token.created_at = Now();
  if (!expires_at.empty()) {
    KENNING_ASSIGN_OR_RETURN(int64_t ms, ParseUtcMillis(expires_at));
    out.token.expires_at = FormatUtcMillis(ms);
  }
  KENNING_ASSIGN_OR_RETURN(out.plaintext, GenerateTokenText());
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(
        auto stmt, db.Prepare("INSERT INTO api_tokens (name, role, token_sha256, created_by, "
                              "created_at, expires_at) VALUES (?, ?, ?, ?, ?, ?) RETURNING id"));
    stmt.BindAll(out.token.name, RoleName(role), HashTokenText(out.plaintext), actor.name,
                 out.token.created_at,
                 out.token.expires_at.empty() ? std::optional<std::string>()
                                              : std::optional<std::string>(out.token.expires_at));
    KENNING_ASSIGN_OR_RETURN(out.token.id, stmt.RunReturningId());
    json details = {{"name", name}, {"role", RoleName(role)}, {"expires_at", out.token.expires_at}};
    return AppendAuditIn(db, ChangeEntry(actor, "token.create", "token",
                                         std::to_string(out.token.id), DumpJson(details)))
        .status();
  }));
  return out;
}

StatusOr<ApiToken> SqlStore::VerifyToken(const std::string& plaintext) {
  ApiToken token;
  std::string now = Now();
  KENNING_RETURN_IF_ERROR(Read([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("SELECT " + std::string(kTokenColumns) +
                                                   " FROM api_tokens WHERE token_sha256 = ?"));
    stmt.BindAll(HashTokenText(plaintext));
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row) return UnauthenticatedError("unknown token; ask an administrator for one");
    KENNING_ASSIGN_OR_RETURN(token, TokenFromRow(stmt));
    return Status::Ok();
  }));
  if (!token.revoked_at.empty()) {
    return UnauthenticatedError("token '" + token.name + "' was revoked at " + token.revoked_at);
  }
  if (!token.expires_at.empty() && token.expires_at <= now) {
    return UnauthenticatedError("token '" + token.name + "' expired at " + token.expires_at);
  }
  return token;
}

Status SqlStore::RevokeToken(int64_t id, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  return Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("SELECT " + std::string(kTokenColumns) +
                                                   " FROM api_tokens WHERE id = ?"));
    stmt.BindAll(id);
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row) return NotFoundError("no token with id " + std::to_string(id));
    KENNING_ASSIGN_OR_RETURN(ApiToken token, TokenFromRow(stmt));
    if (!token.revoked_at.empty()) return Status::Ok();  // already revoked: nothing changes
    KENNING_ASSIGN_OR_RETURN(auto update,
                             db.Prepare("UPDATE api_tokens SET revoked_at = ? WHERE id = ?"));
    update.BindAll(Now(), id);
    KENNING_RETURN_IF_ERROR(update.Run());
    json details = {{"name", token.name}, {"role", RoleName(token.role)}};
    return AppendAuditIn(db, ChangeEntry(actor, "token.revoke", "token", std::to_string(id),
                                         DumpJson(details)))
        .status();
  });
}

StatusOr<std::vector<ApiToken>> SqlStore::ListTokens() {
  std::vector<ApiToken> out;
  KENNING_RETURN_IF_ERROR(Read([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("SELECT " + std::string(kTokenColumns) +
                                                   " FROM api_tokens ORDER BY id"));
    KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
      KENNING_ASSIGN_OR_RETURN(auto t, TokenFromRow(stmt));
      out.push_back(std::move(t));
      return Status::Ok();
    }));
    return Status::Ok();
  }));
  return out;
}

StatusOr<int64_t> SqlStore::SaveReferenceSet(const ReferenceSetRecord& set, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  KENNING_RETURN_IF_ERROR(CheckReferenceSet(set));
  int64_t id = 0;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    std::string now = Now();
    KENNING_ASSIGN_OR_RETURN(auto stmt,
                             db.Prepare("INSERT INTO reference_sets (dataset, visual_embedder, "
                                        "semantic_embedder, visual_dim, semantic_dim, created_by, "
                                        "created_at) VALUES (?, ?, ?, ?, ?, ?, ?) RETURNING id"));
    stmt.BindAll(set.dataset, set.visual_embedder, set.semantic_embedder, set.visual_dim,
                 set.semantic_dim, actor.name, now);
    KENNING_ASSIGN_OR_RETURN(id, stmt.RunReturningId());
    int64_t images = 0;
    for (size_t i = 0; i < set.environments.size(); ++i) {
      const ReferenceEnvironmentRecord& e = set.environments[i];
      KENNING_ASSIGN_OR_RETURN(
          auto env, db.Prepare("INSERT INTO reference_environments (set_id, position, name, "
                               "phrase, image_count, visual, semantic, image_ids) VALUES (?, ?, "
                               "?, ?, ?, ?, ?, ?)"));
      env.BindAll(id, static_cast<int64_t>(i), e.name, e.phrase.empty() ? e.name : e.phrase,
                  e.image_count, FloatBlob(e.visual), FloatBlob(e.semantic),
                  DumpJson(json(e.image_ids)));
      KENNING_RETURN_IF_ERROR(env.Run());
      images += e.image_count;
    }
    KENNING_ASSIGN_OR_RETURN(auto old, db.Prepare("DELETE FROM reference_sets WHERE id < ?"));
    old.BindAll(id);
    KENNING_RETURN_IF_ERROR(old.Run());
    KENNING_RETURN_IF_ERROR(MarkReferenceConcepts(db, set, actor.name, now));
    json details = {{"dataset", set.dataset},
                    {"visual_embedder", set.visual_embedder},
                    {"semantic_embedder", set.semantic_embedder},
                    {"visual_dim", set.visual_dim},
                    {"semantic_dim", set.semantic_dim},
                    {"environments", set.environments.size()},
                    {"images", images}};
    return AppendAuditIn(db, ChangeEntry(actor, "reference_set.save", "reference_set",
                                         std::to_string(id), DumpJson(details)))
        .status();
  }));
  return id;
}

StatusOr<ReferenceSetRecord> SqlStore::LoadReferenceSet() {
  ReferenceSetRecord set;
  KENNING_RETURN_IF_ERROR(Read([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(auto stmt,
                             db.Prepare("SELECT id, dataset, visual_embedder, semantic_embedder, "
                                        "visual_dim, semantic_dim, created_by, created_at FROM "
                                        "reference_sets ORDER BY id DESC LIMIT 1"));
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row)
      return NotFoundError("no reference set saved yet; build one with 'kenning references'");
    set = {stmt.Int(0), stmt.Text(1), stmt.Text(2), stmt.Text(3), stmt.Int(4),
           stmt.Int(5), {},           stmt.Text(6), stmt.Text(7)};
    KENNING_ASSIGN_OR_RETURN(
        auto envs, db.Prepare("SELECT name, phrase, image_count, visual, semantic, image_ids "
                              "FROM reference_environments WHERE set_id = ? ORDER BY position"));
    envs.BindAll(set.id);
    KENNING_RETURN_IF_ERROR(envs.ForEachRow([&]() -> Status {
      ReferenceEnvironmentRecord e;
      e.name = envs.Text(0);
      e.phrase = envs.Text(1);
      e.image_count = envs.Int(2);
      KENNING_ASSIGN_OR_RETURN(e.visual, envs.Floats(3, e.image_count * set.visual_dim));
      KENNING_ASSIGN_OR_RETURN(e.semantic, envs.Floats(4));
      KENNING_ASSIGN_OR_RETURN(json ids, ParseJson(envs.Text(5), "stored image ids"));
      if (!ids.is_array()) return DataLossError("stored image ids are not a list");
      for (const json& image_id : ids) {
        if (!image_id.is_string()) return DataLossError("a stored image id is not text");
        e.image_ids.push_back(image_id.get<std::string>());
      }
      set.environments.push_back(std::move(e));
      return Status::Ok();
    }));
    return Status::Ok();
  }));
  return set;
}

StatusOr<int64_t> SqlStore::SaveCalibrationReport(const CalibrationRecord& r, const Actor& actor) {
  KENNING_RETURN_IF_ERROR(CheckActor(actor));
  auto report = ParseJson(r.report_json, "the calibration report");
  if (!report.ok() || !report->is_object()) {
    return InvalidArgumentError("the calibration report must be a JSON object");
  }
  int64_t id = 0;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(
        auto stmt, db.Prepare("INSERT INTO calibration_reports (space, embedder, dataset, n, "
                              "s_star, mean_distance, report, created_by, created_at) VALUES "
                              "(?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id"));
    stmt.BindAll(r.space, r.embedder, r.dataset, r.n, r.s_star, r.mean_distance, r.report_json,
                 actor.name, Now());
    KENNING_ASSIGN_OR_RETURN(id, stmt.RunReturningId());
    json details = {{"space", r.space},     {"embedder", r.embedder},
                    {"dataset", r.dataset}, {"n", r.n},
                    {"s_star", r.s_star},   {"mean_distance", r.mean_distance}};
    return AppendAuditIn(db, ChangeEntry(actor, "calibration.save", "calibration",
                                         std::to_string(id), DumpJson(details)))
        .status();
  }));
  return id;
}

StatusOr<CalibrationRecord> SqlStore::LatestCalibrationReport(const std::string& space) {
  CalibrationRecord r;
  KENNING_RETURN_IF_ERROR(Read([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(
        auto stmt, db.Prepare("SELECT id, space, embedder, dataset, n, s_star, mean_distance, "
                              "report, created_by, created_at FROM calibration_reports WHERE "
                              "(?1 = '' OR space = ?1) ORDER BY id DESC LIMIT 1"));
    stmt.BindAll(space);
    KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
    if (!row) return NotFoundError("no calibration report yet; run 'kenning calibrate'");
    r = {stmt.Int(0),    stmt.Text(1),   stmt.Text(2), stmt.Text(3), stmt.Int(4),
         stmt.Double(5), stmt.Double(6), stmt.Text(7), stmt.Text(8), stmt.Text(9)};
    return Status::Ok();
  }));
  return r;
}

}  // namespace kenning::ontology
