#include "server/json_body.h"

#include <charconv>

#include "ontology/json_mapping.h"
#include "server/problem.h"

namespace kenning::server {

using nlohmann::json;

nlohmann::json ParseJsonObject(const HttpRequest& request) {
  std::string type = request.Header("Content-Type");
  if (type.rfind("application/json", 0) != 0) {
    throw Problem(415, "unsupported-media-type",
                  "send the body as application/json (got '" +
                      (type.empty() ? std::string("no content type") : type) + "')");
  }
  return ParseJsonObject(std::string_view(request.body));
}

nlohmann::json ParseJsonObject(std::string_view body) {
  auto parsed = ontology::ParseJson(body, "the request body", kMaxJsonDepth);
  if (!parsed.ok()) throw Problem(400, "malformed-json", parsed.status().message());
  if (!parsed->is_object()) {
    throw Problem(400, "invalid-input", "the request body must be a JSON object");
  }
  return *std::move(parsed);
}

namespace {

[[noreturn]] void WrongType(const char* field, const char* expected) {
  throw Problem(400, "invalid-input", std::string("field '") + field + "' must be " + expected,
                field);
}

const json* Find(const json& j, const char* field) {
  auto it = j.find(field);
  return it == j.end() || it->is_null() ? nullptr : &*it;
}

}  // namespace

std::string RequiredString(const json& j, const char* field) {
  auto v = OptionalString(j, field);
  if (!v) WrongType(field, "present (a string)");
  return *v;
}

std::optional<std::string> OptionalString(const json& j, const char* field) {
  const json* v = Find(j, field);
  if (!v) return std::nullopt;
  if (!v->is_string()) WrongType(field, "a string");
  return v->get<std::string>();
}

bool RequiredBool(const json& j, const char* field) {
  const json* v = Find(j, field);
  if (!v) WrongType(field, "present (true or false)");
  if (!v->is_boolean()) WrongType(field, "true or false");
  return v->get<bool>();
}

std::optional<int64_t> OptionalInt(const json& j, const char* field) {
  const json* v = Find(j, field);
  if (!v) return std::nullopt;
  if (!v->is_number_integer()) WrongType(field, "an integer");
  return v->get<int64_t>();
}

std::optional<double> OptionalNumber(const json& j, const char* field) {
  const json* v = Find(j, field);
  if (!v) return std::nullopt;
  if (!v->is_number()) WrongType(field, "a number");
  return v->get<double>();
}

int64_t QueryInt(const HttpRequest& request, const std::string& key, int64_t fallback, int64_t lo,
                 int64_t hi) {
  auto text = request.Query(key);
  if (!text) return fallback;
  int64_t value = 0;
  auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec != std::errc() || end != text->data() + text->size() || value < lo || value > hi) {
    throw Problem(400, "invalid-input",
                  "query parameter '" + key + "' must be an integer from " + std::to_string(lo) +
                      " to " + std::to_string(hi),
                  key);
  }
  return value;
}

HttpResponse JsonResponse(const json& j, int status) {
  return HttpResponse::Json(status, ontology::DumpJson(j));
}

}  // namespace kenning::server
