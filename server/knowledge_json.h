#ifndef KENNING_SERVER_KNOWLEDGE_JSON_H_
#define KENNING_SERVER_KNOWLEDGE_JSON_H_

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ontology/competence_statement.h"
#include "ontology/knowledge_graph.h"
#include "server/problem.h"
#include "server/route.h"

namespace kenning::server {

//! The wire form of a statement (docs/api.md "Statements"): the stored
//! fields plus `text`, the sentence it was parsed from or
//! "<polarity words> in <concept>".
nlohmann::json StatementJson(const ontology::CompetenceStatement& s);

//! The concepts within `depth` hops of `id` (over relations of either type
//! and direction) and every relation among them:
//! {"nodes": [{"id", "name"}], "edges": [{"from", "to", "type"}]}. The
//! concept must exist.
nlohmann::json Neighbourhood(const ontology::KnowledgeGraph& graph, int64_t id, int depth);

//! A problem whose answer carries more members than Problem has, such as
//! `current` (stale-version) or `accepted_forms` (unparseable-statement).
//! Only a handler wrapped in WithProblemExtras renders `extra`; elsewhere
//! it degrades to a plain Problem.
struct ExtendedProblem : Problem {
  ExtendedProblem(Problem problem, nlohmann::json extra)
      : Problem(std::move(problem)), extra(std::move(extra)) {}
  nlohmann::json extra;  //!< an object merged into the problem JSON
};

//! `handler`, answering an ExtendedProblem it throws with all its members.
RouteHandler WithProblemExtras(RouteHandler handler);

}  // namespace kenning::server

#endif  // KENNING_SERVER_KNOWLEDGE_JSON_H_
