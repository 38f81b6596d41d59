#include "server/knowledge_json.h"

#include <map>
#include <set>
#include <vector>

#include "ontology/json_mapping.h"

namespace kenning::server {

using nlohmann::json;

json StatementJson(const ontology::CompetenceStatement& s) {
  json j = ontology::ToJson(s);
  j["text"] = !s.source_text.empty()                         ? s.source_text
              : s.polarity == ontology::Polarity::kCompetent ? "competent in " + s.concept_text
                                                             : "not competent in " + s.concept_text;
  return j;
}

json Neighbourhood(const ontology::KnowledgeGraph& graph, int64_t id, int depth) {
  std::map<int64_t, std::vector<int64_t>> adjacent;
  for (const ontology::Relation& r : graph.relations()) {
    adjacent[r.from].push_back(r.to);
    adjacent[r.to].push_back(r.from);
  }
  std::set<int64_t> seen = {id};
  std::vector<int64_t> frontier = {id};
  for (int hop = 0; hop < depth && !frontier.empty(); ++hop) {
    std::vector<int64_t> next;
    for (int64_t at : frontier) {
      for (int64_t to : adjacent[at]) {
        if (seen.insert(to).second) next.push_back(to);
      }
    }
    frontier = std::move(next);
  }
  json nodes = json::array(), edges = json::array();
  for (int64_t n : seen) nodes.push_back({{"id", n}, {"name", graph.Get(n)->name}});
  for (const ontology::Relation& r : graph.relations()) {
    if (seen.count(r.from) && seen.count(r.to)) {
      edges.push_back({{"from", r.from}, {"to", r.to}, {"type", RelationTypeName(r.type)}});
    }
  }
  return {{"nodes", nodes}, {"edges", edges}};
}

RouteHandler WithProblemExtras(RouteHandler handler) {
  return [handler = std::move(handler)](RequestContext& ctx) {
    try {
      return handler(ctx);
    } catch (const ExtendedProblem& p) {
      HttpResponse r = ProblemResponse(p);
      json j = json::parse(r.body);
      j.update(p.extra);
      r.body = ontology::DumpJson(j);
      return r;
    }
  };
}

}  // namespace kenning::server
