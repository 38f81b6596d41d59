// API tokens for admins: create (the plaintext is shown once), list, revoke.
#include "ontology/clock.h"
#include "server/api.h"
#include "server/json_body.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

// Never the hash, never the plaintext.
json TokenJson(const ontology::ApiToken& t) {
  auto or_null = [](const std::string& s) { return s.empty() ? json() : json(s); };
  return {{"id", t.id},
          {"name", t.name},
          {"role", ontology::RoleName(t.role)},
          {"created_by", t.created_by},
          {"created_at", t.created_at},
          {"expires_at", or_null(t.expires_at)},
          {"revoked_at", or_null(t.revoked_at)}};
}

std::string TokenName(const json& body) {
  std::string name = RequiredString(body, "name");
  if (name.empty() || name.size() > 128) {
    throw Problem(400, "invalid-input", "field 'name' must have 1 to 128 bytes", "name");
  }
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) {
      throw Problem(400, "invalid-input", "field 'name' must not contain control characters",
                    "name");
    }
  }
  return name;
}

// "" (never) or a future UTC time in the stored form.
std::string ExpiresAt(const json& body) {
  auto text = OptionalString(body, "expires_at");
  if (!text || text->empty()) return "";
  auto ms = ontology::ParseUtcMillis(*text);
  if (!ms.ok()) {
    throw Problem(400, "invalid-input",
                  "field 'expires_at' must be a UTC time such as 2027-01-31T00:00:00Z",
                  "expires_at");
  }
  if (*ms <= ontology::NowUnixMillis()) {
    throw Problem(400, "invalid-input", "field 'expires_at' is in the past", "expires_at");
  }
  return ontology::FormatUtcMillis(*ms);
}

HttpResponse CreateToken(RequestContext& ctx, ApiState& state) {
  json body = ParseJsonObject(ctx.http);
  const std::string name = TokenName(body);
  auto role = ontology::ParseRole(RequiredString(body, "role"));
  if (!role.ok()) {
    throw Problem(400, "invalid-input", "field 'role' must be one of robot, expert, auditor, admin",
                  "role");
  }
  auto created = state.deps.store->CreateToken(name, *role, ExpiresAt(body), ctx.actor);
  Check(created.status());
  json j = TokenJson(created->token);
  j["token"] = created->plaintext;
  return JsonResponse(j, 201);
}

}  // namespace

std::vector<Route> AdminRoutes(ApiState& state) {
  return {
      {"POST", "/v1/tokens", kAdmin,
       [&state](RequestContext& ctx) { return CreateToken(ctx, state); }},
      {"GET", "/v1/tokens", kAdmin,
       [&state](RequestContext&) {
         auto tokens = state.deps.store->ListTokens();
         Check(tokens.status());
         json out = json::array();
         for (const auto& t : *tokens) out.push_back(TokenJson(t));
         return JsonResponse({{"tokens", out}});
       }},
      {"DELETE", "/v1/tokens/{id}", kAdmin,
       [&state](RequestContext& ctx) {
         const int64_t id = ctx.Id("id", "token");
         Check(state.deps.store->RevokeToken(id, ctx.actor));
         // A cached verification would keep the token alive up to the TTL.
         state.auth->Invalidate();
         auto tokens = state.deps.store->ListTokens();
         Check(tokens.status());
         for (const auto& t : *tokens) {
           if (t.id == id) return JsonResponse(TokenJson(t));
         }
         throw Problem(404, "not-found", "no token " + std::to_string(id));
       }},
  };
}

}  // namespace kenning::server
