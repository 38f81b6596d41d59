// The knowledge graph (concepts, relations) and reference environments;
// statements are in server/knowledge_statement_routes.cc, skills in
// server/skill_routes.cc.
#include "server/knowledge_routes.h"

#include "ontology/json_mapping.h"
#include "server/fleet_sync.h"
#include "server/json_body.h"
#include "server/knowledge_body.h"
#include "server/knowledge_json.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

ontology::KnowledgeGraph LoadGraph(ApiState& state) {
  auto graph = state.deps.store->LoadGraph();
  Check(graph.status());
  return *std::move(graph);
}

const ontology::Concept& FindConcept(const ontology::KnowledgeGraph& graph, int64_t id) {
  const ontology::Concept* c = graph.Get(id);
  if (c == nullptr) throw Problem(404, "not-found", "no concept with id " + std::to_string(id));
  return *c;
}

HttpResponse Changed(ApiState& state, const char* action, const char* entity, int64_t id,
                     json answer, int status) {
  KnowledgeChanged(state, "knowledge.changed",
                   {{"action", action}, {"entity", entity}, {"id", id}});
  return JsonResponse(answer, status);
}

HttpResponse AddRelation(RequestContext& ctx, ApiState& state) {
  const int64_t from = ctx.Id("id", "concept");
  json body = ParseJsonObject(ctx.http);
  ontology::KnowledgeGraph graph = LoadGraph(state);
  FindConcept(graph, from);
  ontology::RelationDraft draft = RelationBody(body, from, graph);
  auto r = state.deps.store->AddRelation(draft, ctx.actor);
  // The store refuses a cycle as invalid input; the API names it apart.
  if (r.status().code() == StatusCode::kInvalidArgument &&
      draft.type == ontology::RelationType::kIsA && draft.from != draft.to &&
      graph.IsA(draft.to, draft.from)) {
    throw Problem(422, "cycle", r.status().message(), "to");
  }
  Check(r.status(), "to");
  return Changed(state, "created", "relation", r->id, ontology::ToJson(*r), 201);
}

HttpResponse DeleteRelation(RequestContext& ctx, ApiState& state) {
  const int64_t id = ctx.Id("id", "relation");
  ontology::KnowledgeGraph graph = LoadGraph(state);
  json deleted;
  for (const ontology::Relation& r : graph.relations()) {
    if (r.id == id) deleted = ontology::ToJson(r);
  }
  if (deleted.is_null())
    throw Problem(404, "not-found", "no relation with id " + std::to_string(id));
  CheckEdit(state.deps.store->DeleteRelation(id, ctx.actor));
  return Changed(state, "deleted", "relation", id, deleted, 200);
}

json Environments(ApiState& state) {
  std::shared_ptr<const reasoning::ModelSnapshot> snap = state.deps.service->snapshot();
  std::vector<int64_t> images(snap->visual->environment_count(), 0);
  for (int e : snap->visual->image_environment()) ++images.at(static_cast<size_t>(e));
  json out = json::array();
  for (size_t e = 0; e < images.size(); ++e) {
    out.push_back({{"name", snap->visual->name(e)}, {"images", images[e]}});
  }
  return {{"environments", out}};
}

}  // namespace

void KnowledgeChanged(ApiState& state, const std::string& event, const json& data) {
  Status reloaded = state.deps.service->ReloadKnowledge();
  if (!reloaded.ok()) {
    // The change is stored; the model takes it as soon as the store answers again.
    if (state.fleet != nullptr) state.fleet->ReloadKnowledgeLater();
    throw Problem(
        500, "internal",
        "the change was saved, but the model could not be rebuilt from it: " + reloaded.message());
  }
  state.events.Publish(event, ontology::DumpJson(data));
}

std::vector<Route> KnowledgeRoutes(ApiState& state) {
  std::vector<Route> routes = {
      {"GET", "/v1/concepts", kExpert | kAuditor,
       [&state](RequestContext&) {
         ontology::KnowledgeGraph graph = LoadGraph(state);
         json concepts = json::array(), relations = json::array();
         for (const auto& c : graph.concepts()) concepts.push_back(ontology::ToJson(c));
         for (const auto& r : graph.relations()) relations.push_back(ontology::ToJson(r));
         return JsonResponse({{"concepts", concepts}, {"relations", relations}});
       }},
      {"POST", "/v1/concepts", kExpert,
       [&state](RequestContext& ctx) {
         auto c =
             state.deps.store->CreateConcept(ConceptBody(ParseJsonObject(ctx.http)), ctx.actor);
         Check(c.status(), "name");
         return Changed(state, "created", "concept", c->id, ontology::ToJson(*c), 201);
       }},
      {"DELETE", "/v1/concepts/{id}", kExpert,
       [&state](RequestContext& ctx) {
         const int64_t id = ctx.Id("id", "concept");
         json deleted = ontology::ToJson(FindConcept(LoadGraph(state), id));
         CheckEdit(state.deps.store->DeleteConcept(id, ctx.actor));
         return Changed(state, "deleted", "concept", id, deleted, 200);
       }},
      {"POST", "/v1/concepts/{id}/relations", kExpert,
       [&state](RequestContext& ctx) { return AddRelation(ctx, state); }},
      {"DELETE", "/v1/relations/{id}", kExpert,
       [&state](RequestContext& ctx) { return DeleteRelation(ctx, state); }},
      {"GET", "/v1/concepts/{id}/graph", kExpert | kAuditor,
       [&state](RequestContext& ctx) {
         const int64_t id = ctx.Id("id", "concept");
         const int depth = static_cast<int>(QueryInt(ctx.http, "depth", 2, 0, 6));
         ontology::KnowledgeGraph graph = LoadGraph(state);
         FindConcept(graph, id);
         return JsonResponse(Neighbourhood(graph, id, depth));
       }},
      {"GET", "/v1/environments", kExpert | kAuditor,
       [&state](RequestContext&) { return JsonResponse(Environments(state)); }},
  };
  for (Route& r : StatementRoutes(state)) routes.push_back(std::move(r));
  return routes;
}

}  // namespace kenning::server
