#ifndef KENNING_SERVER_KNOWLEDGE_ROUTES_H_
#define KENNING_SERVER_KNOWLEDGE_ROUTES_H_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/api.h"

namespace kenning::server {

//! /v1/statements... (server/knowledge_statement_routes.cc); part of
//! KnowledgeRoutes.
std::vector<Route> StatementRoutes(ApiState& state);

//! After a committed change of statements or the graph: rebuilds the model
//! the assessments read, then publishes `event` with `data`. Throws a 500
//! Problem saying the change was saved when the model cannot be rebuilt.
void KnowledgeChanged(ApiState& state, const std::string& event, const nlohmann::json& data);

}  // namespace kenning::server

#endif  // KENNING_SERVER_KNOWLEDGE_ROUTES_H_
