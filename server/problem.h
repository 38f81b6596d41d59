#ifndef KENNING_SERVER_PROBLEM_H_
#define KENNING_SERVER_PROBLEM_H_

#include <stdexcept>
#include <string>

#include "base/status.h"
#include "server/http.h"

namespace kenning::server {

//! An RFC 9457 problem that ends a request. Handlers throw it (through
//! Check/Fail below); the API's single error wrapper turns it into an
//! application/problem+json answer. `type` is a stable slug, served as
//! "/problems/<slug>"; `field` names the offending input when there is one.
struct Problem : std::runtime_error {
  Problem(int status, std::string type, std::string detail, std::string field = "")
      : std::runtime_error(detail),
        status(status),
        type(std::move(type)),
        detail(std::move(detail)),
        field(std::move(field)) {}
  int status;
  std::string type;
  std::string detail;
  std::string field;
  Headers headers;  //!< sent with the answer (Retry-After, ...)
};

//! The one mapping from kenning's status codes to HTTP: invalid_argument →
//! 400 "invalid-input", not_found → 404, conflict → 409, failed_precondition
//! → 409, resource_exhausted → 413, data_loss → 422, unauthenticated → 401,
//! permission_denied → 403, unavailable → 503, internal → 500.
Problem ProblemFromStatus(const Status& status, std::string field = "");

//! Throws ProblemFromStatus(status) unless ok.
inline void Check(const Status& status, const std::string& field = "") {
  if (!status.ok()) throw ProblemFromStatus(status, field);
}

//! The problem+json answer (with a title for the status).
HttpResponse ProblemResponse(const Problem& problem);

//! "Bad Request", "Not Found", ... for the statuses kenning answers.
const char* StatusTitle(int status);

}  // namespace kenning::server

#endif  // KENNING_SERVER_PROBLEM_H_
