#include "cli/client_status.h"

namespace kenning::cli {

Status ClientStatus(const std::string& what, const client::Error& e) {
  const std::string message = what + ": " + e.what();
  switch (e.status()) {
    case 401: return UnauthenticatedError(message + " (check the token)");
    case 403: return PermissionDeniedError(message + " (check the token's role)");
    case 404: return NotFoundError(message);
    case 400:
    case 422: return InvalidArgumentError(message);
    default: return UnavailableError(message + (e.status() == 0 ? " (see --url)" : ""));
  }
}

}  // namespace kenning::cli
