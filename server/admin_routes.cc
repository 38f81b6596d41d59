#include "server/api.h"

namespace kenning::server {

std::vector<Route> AdminRoutes(ApiState&) { return {}; }

}  // namespace kenning::server
