// Competence statements: list, read, create, edit, delete, parse, preview.
#include "ontology/json_mapping.h"
#include "ontology/skill.h"
#include "ontology/statement_parser.h"
#include "server/json_body.h"
#include "server/knowledge_body.h"
#include "server/knowledge_json.h"
#include "server/knowledge_routes.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

// The statement as an answer, with its version as the ETag for If-Match.
HttpResponse StatementResponse(const ontology::CompetenceStatement& s, int status = 200) {
  HttpResponse r = JsonResponse(StatementJson(s), status);
  r.headers["ETag"] = "\"" + std::to_string(s.version) + "\"";
  return r;
}

// Checks the outcome of an edit; a stale version is 409 "stale-version"
// carrying the statement as it is stored now.
void CheckVersioned(const Status& status, int64_t id, ApiState& state) {
  if (status.code() == StatusCode::kConflict) {
    auto current = state.deps.store->GetStatement(id);
    if (current.ok()) {
      throw ExtendedProblem(Problem(409, "stale-version", status.message(), "version"),
                            {{"current", StatementJson(*current)}});
    }
  }
  CheckEdit(status, "version");
}

HttpResponse Changed(ApiState& state, const char* action, const ontology::CompetenceStatement& s,
                     int status) {
  KnowledgeChanged(state, "statement.changed",
                   {{"action", action}, {"statement", StatementJson(s)}});
  return StatementResponse(s, status);
}

// What a draft says, as parse and preview answer it.
json Summary(const ontology::StatementDraft& d) {
  std::string skill = ontology::NormalizeName(d.skill);
  return {{"polarity", ontology::PolarityName(d.polarity)},
          {"concept", ontology::NormalizeName(d.concept_text)},
          {"skill", skill.empty() ? std::string(ontology::kDefaultSkill) : skill}};
}

HttpResponse Preview(RequestContext& ctx, ApiState& state) {
  ontology::StatementDraft d = StatementBody(ParseJsonObject(ctx.http));
  json statement = Summary(d);
  auto preview = state.deps.service->Preview(statement["concept"].get<std::string>(),
                                             d.polarity == ontology::Polarity::kCompetent,
                                             d.source_text, statement["skill"].get<std::string>());
  const char* field = d.source_text.empty() ? "concept" : "text";
  // A concept no word vector and no relation knows is the caller's to fix.
  if (preview.status().code() == StatusCode::kNotFound) {
    throw Problem(400, "invalid-input", preview.status().message(), field);
  }
  Check(preview.status(), field);
  json environments = json::array();
  for (const reasoning::EnvironmentPreview& p : preview->environments) {
    const reasoning::ExpertEvidence& e = p.evidence;
    environments.push_back({{"environment", e.environment},
                            {"visual", e.visual},
                            {"semantic", e.semantic},
                            {"p", e.p},
                            {"path", e.path},
                            {"images", p.images},
                            {"acted_on", p.acted_on}});
  }
  json warnings = json::array();
  if (preview->acted_on == 0) {
    warnings.push_back("at the threshold " + std::to_string(preview->threshold).substr(0, 4) +
                       " this statement would send none of the " + std::to_string(preview->images) +
                       " reference images to " + preview->action +
                       "; relate the concept to the environments it means in the knowledge "
                       "graph (is_a), or word it as they are named");
  }
  return JsonResponse({{"statement", statement},
                       {"threshold", preview->threshold},
                       {"action", preview->action},
                       {"acted_on", preview->acted_on},
                       {"images", preview->images},
                       {"warnings", warnings},
                       {"environments", environments}});
}

}  // namespace

std::vector<Route> StatementRoutes(ApiState& state) {
  ontology::Store& store = *state.deps.store;
  std::vector<Route> routes = {
      {"GET", "/v1/statements", kExpert | kAuditor,
       [&store](RequestContext& ctx) {
         ontology::StatementFilter filter;
         filter.skill = ontology::NormalizeName(ctx.http.Query("skill").value_or(""));
         auto list = store.ListStatements(filter);
         Check(list.status());
         json out = json::array();
         for (const auto& s : *list) out.push_back(StatementJson(s));
         return JsonResponse({{"statements", out}});
       }},
      {"GET", "/v1/statements/{id}", kExpert | kAuditor,
       [&store](RequestContext& ctx) {
         auto s = store.GetStatement(ctx.Id("id", "statement"));
         Check(s.status());
         return StatementResponse(*s);
       }},
      {"POST", "/v1/statements", kExpert,
       [&state, &store](RequestContext& ctx) {
         ontology::StatementDraft draft = StatementBody(ParseJsonObject(ctx.http));
         auto s = store.CreateStatement(draft, ctx.actor);
         Check(s.status());
         return Changed(state, "created", *s, 201);
       }},
      {"PUT", "/v1/statements/{id}", kExpert,
       [&state, &store](RequestContext& ctx) {
         const int64_t id = ctx.Id("id", "statement");
         json body = ParseJsonObject(ctx.http);
         ontology::StatementDraft draft = StatementBody(body);
         auto s = store.UpdateStatement(id, ExpectedVersion(ctx.http, &body), draft, ctx.actor);
         CheckVersioned(s.status(), id, state);
         return Changed(state, "updated", *s, 200);
       }},
      {"DELETE", "/v1/statements/{id}", kExpert,
       [&state, &store](RequestContext& ctx) {
         const int64_t id = ctx.Id("id", "statement");
         auto s = store.DeleteStatement(id, ExpectedVersion(ctx.http, nullptr), ctx.actor);
         CheckVersioned(s.status(), id, state);
         return Changed(state, "deleted", *s, 200);
       }},
      {"POST", "/v1/statements/parse", kExpert,
       [](RequestContext& ctx) {
         json body = ParseJsonObject(ctx.http);
         return JsonResponse(Summary(StatementBody({{"text", RequiredString(body, "text")}})));
       }},
      {"POST", "/v1/statements/preview", kExpert,
       [&state](RequestContext& ctx) { return Preview(ctx, state); }},
  };
  for (Route& r : routes) r.handler = WithProblemExtras(std::move(r.handler));
  return routes;
}

}  // namespace kenning::server
