#include "server/api.h"

namespace kenning::server {

std::vector<Route> KnowledgeRoutes(ApiState&) { return {}; }

}  // namespace kenning::server
