#ifndef KENNING_SERVER_JSON_BODY_H_
#define KENNING_SERVER_JSON_BODY_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "server/http.h"
#include "server/route.h"

namespace kenning::server {

//! Deepest JSON nesting a request body may have.
inline constexpr int kMaxJsonDepth = 64;

//! The body as a JSON object. Throws a Problem: 415 unless the content type
//! is application/json, 400 "malformed-json" for bad syntax or nesting
//! deeper than kMaxJsonDepth, 400 "invalid-input" unless it is an object.
nlohmann::json ParseJsonObject(const HttpRequest& request);
//! The same for a body already known to be JSON (no content-type check).
nlohmann::json ParseJsonObject(std::string_view body);

//! Typed field access that throws a 400 Problem naming the field when it is
//! missing (Required*) or of the wrong type.
std::string RequiredString(const nlohmann::json& j, const char* field);
std::optional<std::string> OptionalString(const nlohmann::json& j, const char* field);
bool RequiredBool(const nlohmann::json& j, const char* field);
std::optional<int64_t> OptionalInt(const nlohmann::json& j, const char* field);
std::optional<double> OptionalNumber(const nlohmann::json& j, const char* field);

//! An integer query parameter in [lo, hi]; absent: `fallback`.
int64_t QueryInt(const HttpRequest& request, const std::string& key, int64_t fallback, int64_t lo,
                 int64_t hi);

//! A JSON answer (compact; invalid UTF-8 replaced).
HttpResponse JsonResponse(const nlohmann::json& j, int status = 200);

}  // namespace kenning::server

#endif  // KENNING_SERVER_JSON_BODY_H_
