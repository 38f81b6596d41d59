#include "server/problem.h"

#include <nlohmann/json.hpp>

#include "ontology/json_mapping.h"

namespace kenning::server {

Problem ProblemFromStatus(const Status& status, std::string field) {
  int http = 500;
  std::string type = "internal";
  switch (status.code()) {
    case StatusCode::kOk:
    case StatusCode::kInternal: break;
    case StatusCode::kInvalidArgument: http = 400, type = "invalid-input"; break;
    case StatusCode::kNotFound: http = 404, type = "not-found"; break;
    case StatusCode::kConflict: http = 409, type = "conflict"; break;
    case StatusCode::kFailedPrecondition: http = 409, type = "failed-precondition"; break;
    case StatusCode::kResourceExhausted: http = 413, type = "too-large"; break;
    case StatusCode::kDataLoss: http = 422, type = "unprocessable"; break;
    case StatusCode::kUnauthenticated: http = 401, type = "unauthenticated"; break;
    case StatusCode::kPermissionDenied: http = 403, type = "forbidden"; break;
    case StatusCode::kUnavailable: http = 503, type = "unavailable"; break;
  }
  return Problem(http, type, status.message(), std::move(field));
}

const char* StatusTitle(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 406: return "Not Acceptable";
    case 409: return "Conflict";
    case 413: return "Content Too Large";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 428: return "Precondition Required";
    case 429: return "Too Many Requests";
    case 503: return "Service Unavailable";
    default: return status >= 500 ? "Internal Server Error" : "Error";
  }
}

HttpResponse ProblemResponse(const Problem& problem) {
  nlohmann::json j = {{"type", "/problems/" + problem.type},
                      {"title", StatusTitle(problem.status)},
                      {"status", problem.status},
                      {"detail", problem.detail}};
  if (!problem.field.empty()) j["field"] = problem.field;
  HttpResponse r = HttpResponse::Json(problem.status, ontology::DumpJson(j));
  r.content_type = "application/problem+json";
  for (const auto& [name, value] : problem.headers) r.headers[name] = value;
  return r;
}

}  // namespace kenning::server
