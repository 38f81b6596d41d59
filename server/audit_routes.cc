#include "server/api.h"

namespace kenning::server {

std::vector<Route> AuditRoutes(ApiState&) { return {}; }

}  // namespace kenning::server
