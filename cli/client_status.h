#ifndef KENNING_CLI_CLIENT_STATUS_H_
#define KENNING_CLI_CLIENT_STATUS_H_

#include <string>

#include "base/status.h"
#include "clients/cpp/kenning_client.h"

namespace kenning::cli {

//! A refused request of the client library (clients/cpp) as a Status naming
//! `what`, the HTTP status and the problem's detail: Unauthenticated for 401,
//! PermissionDenied for 403, NotFound for 404, InvalidArgument for 400 and
//! 422, Unavailable otherwise (no answer, 429, 503, ...).
Status ClientStatus(const std::string& what, const client::Error& e);

}  // namespace kenning::cli

#endif  // KENNING_CLI_CLIENT_STATUS_H_
