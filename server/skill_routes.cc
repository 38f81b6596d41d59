// Skills: list, create, read, and an admin's change of a skill's settings.
#include "ontology/json_mapping.h"
#include "ontology/skill.h"
#include "server/json_body.h"
#include "server/knowledge_body.h"
#include "server/knowledge_json.h"
#include "server/knowledge_routes.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

// The skill as stored (its settings, null where unset, and their version)
// and "effective": every value in force, the method's where the skill sets
// none, as answers name it in versions.settings.
json SkillJson(const ontology::Skill& s, ApiState& state) {
  // The snapshot is held while its policy is read (a publish may replace it).
  const std::shared_ptr<const reasoning::ModelSnapshot> snap = state.deps.service->snapshot();
  const reasoning::SkillPolicy& policy = snap->Policy(s.name);
  json j = ontology::ToJson(s);
  j["effective"] = {{"known_threshold", reasoning::StopThreshold(policy.method)},
                    {"expert_threshold", policy.method.expert_threshold},
                    {"continue_weight", policy.method.continue_weight},
                    {"prompt_timeout_s", policy.prompt_timeout_ms / 1000},
                    {"fallback", ontology::FallbackActionName(policy.fallback)},
                    {"summary", policy.summary}};
  return j;
}

ontology::Skill FindSkill(RequestContext& ctx, ApiState& state) {
  auto skill = state.deps.store->GetSkill(ctx.params["name"]);
  Check(skill.status());
  return *std::move(skill);
}

// POST /v1/skills is idempotent: an existing name answers 200 with that skill.
// Names follow ontology::SkillName (case-insensitive, stored folded).
HttpResponse CreateSkill(RequestContext& ctx, ApiState& state) {
  json body = ParseJsonObject(ctx.http);
  auto name = ontology::SkillName(RequiredString(body, "name"));
  if (!name.ok()) {
    throw Problem(400, "invalid-input", "field 'name': " + name.status().message(), "name");
  }
  const std::string description = OptionalString(body, "description").value_or("");
  auto created = state.deps.store->CreateSkill(*name, description, ctx.actor);
  if (created.status().code() == StatusCode::kConflict) {
    auto existing = state.deps.store->GetSkill(*name);
    Check(existing.status());
    return JsonResponse(SkillJson(*existing, state));
  }
  Check(created.status(), "name");
  KnowledgeChanged(state, "knowledge.changed",
                   {{"action", "created"}, {"entity", "skill"}, {"id", created->id}});
  return JsonResponse(SkillJson(*created, state), 201);
}

// PATCH /v1/skills/{name}/settings {"version": N, "known_threshold": 0.6, …}:
// the named settings change (null: back to the method's), the others stay.
// The version is that of the settings read (body, ?version= or If-Match); a
// stale one is 409 "stale-version" with the skill as stored now.
HttpResponse PatchSettings(RequestContext& ctx, ApiState& state) {
  ontology::Skill skill = FindSkill(ctx, state);
  json body = ParseJsonObject(ctx.http);
  const int64_t version = ExpectedVersion(ctx.http, &body, "skill");
  body.erase("version");
  ontology::SkillSettings settings = skill.settings;
  Status read = ontology::FromJson(body, &settings);
  if (!read.ok()) throw Problem(400, "invalid-input", read.message());
  auto updated = state.deps.store->UpdateSkillSettings(skill.name, version, settings, ctx.actor);
  if (updated.status().code() == StatusCode::kConflict) {
    auto current = state.deps.store->GetSkill(skill.name);
    if (current.ok()) {
      throw ExtendedProblem(Problem(409, "stale-version", updated.status().message(), "version"),
                            {{"current", SkillJson(*current, state)}});
    }
  }
  Check(updated.status(), "version");
  KnowledgeChanged(state, "skill.settings",
                   {{"skill", updated->name},
                    {"version", updated->version},
                    {"settings", ontology::ToJson(updated->settings)}});
  return JsonResponse(SkillJson(*updated, state));
}

}  // namespace

std::vector<Route> SkillRoutes(ApiState& state) {
  return {
      {"GET", "/v1/skills", kExpert | kAuditor,
       [&state](RequestContext&) {
         auto skills = state.deps.store->ListSkills();
         Check(skills.status());
         json out = json::array();
         for (const auto& s : *skills) out.push_back(SkillJson(s, state));
         return JsonResponse({{"skills", out}});
       }},
      {"POST", "/v1/skills", kExpert,
       [&state](RequestContext& ctx) { return CreateSkill(ctx, state); }},
      {"GET", "/v1/skills/{name}", kExpert | kAuditor,
       [&state](RequestContext& ctx) {
         return JsonResponse(SkillJson(FindSkill(ctx, state), state));
       }},
      {"PATCH", "/v1/skills/{name}/settings", kAdmin,
       WithProblemExtras([&state](RequestContext& ctx) { return PatchSettings(ctx, state); })},
  };
}

}  // namespace kenning::server
