// Every registered route × every way of (not) authenticating: no token, a
// malformed header, an unknown, expired or revoked token, and each role.
// Plus the limit on failed attempts and their audit rows.
#include <gtest/gtest.h>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

class RoleMatrixTest : public ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    if (HasFatalFailure()) return;
    const ontology::Actor op = ontology::LocalOperator();
    auto expired = store_->CreateToken("old", ontology::Role::kAdmin, "2000-01-01T00:00:00Z", op);
    ASSERT_TRUE(expired.ok()) << expired.status().ToString();
    expired_ = expired->plaintext;
    auto revoked = store_->CreateToken("gone", ontology::Role::kAdmin, "", op);
    ASSERT_TRUE(revoked.ok());
    ASSERT_TRUE(store_->RevokeToken(revoked->token.id, op).ok());
    revoked_ = revoked->plaintext;
    auto spare = store_->CreateToken("spare", ontology::Role::kRobot, "", op);
    ASSERT_TRUE(spare.ok());
    spare_token_id_ = spare->token.id;
    HttpResult a = AssessAt(0.2f, 0.2f);
    ASSERT_EQ(a.status, 200) << a.body;
    prompt_id_ = a.json()["prompt"]["id"];
  }

  // A concrete path for a route pattern: real ids where a handler would
  // otherwise stop at "not found" before anything interesting, dummies where
  // a real one would be destroyed (a DELETE by an allowed role).
  std::string Fill(const std::string& pattern) const {
    std::string value = "999999";
    if (pattern.rfind("/v1/prompts/", 0) == 0) value = std::to_string(prompt_id_);
    if (pattern.rfind("/v1/robots/", 0) == 0) value = "r1";
    if (pattern.rfind("/v1/tokens/", 0) == 0) value = std::to_string(spare_token_id_);
    if (pattern == "/{file}") value = "index.html";
    if (pattern == "/vendor/{file}") value = "missing.js";
    std::string out = pattern;
    for (size_t b; (b = out.find('{')) != std::string::npos;) {
      out.replace(b, out.find('}', b) - b + 1, value);
    }
    return out;
  }

  // `authorization` is the whole header line, or "" for none. The event
  // stream never ends: its answer counts as 200 once its headers arrived.
  HttpResult Call(const server::Route& route, const std::string& authorization) {
    std::vector<std::string> headers;
    if (!authorization.empty()) headers.push_back(authorization);
    std::string body;
    if (route.method == "POST" || route.method == "PUT" || route.method == "PATCH") {
      headers.push_back("Content-Type: application/json");
      body = "{}";
    }
    const bool stream = route.pattern == "/v1/events";
    HttpResult r =
        client().Request(route.method, Fill(route.pattern), body, headers, stream ? 700 : 30000);
    if (stream && r.status == 0 && r.header("content-type") == "text/event-stream") r.status = 200;
    return r;
  }

  std::string expired_, revoked_;
  int64_t spare_token_id_ = 0;
  int64_t prompt_id_ = 0;
};

TEST_F(RoleMatrixTest, EveryRouteAnswersEveryCallerAsItsRolesSay) {
  // The matrix fails authentication on purpose ~150 times from one address;
  // the per-address limit is tested below.
  server::AuthOptions unlimited;
  unlimited.max_failures = 1 << 30;
  api_->state().auth = std::make_unique<server::Authenticator>(*store_, unlimited);

  const std::vector<std::pair<std::string, std::string>> bad = {
      {"no token", ""},
      {"malformed header", "Authorization: Token " + token("admin")},
      {"empty bearer", "Authorization: Bearer "},
      {"unknown token", "Authorization: Bearer kn_AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA"},
      {"expired token", "Authorization: Bearer " + expired_},
      {"revoked token", "Authorization: Bearer " + revoked_},
  };
  const std::vector<std::pair<std::string, unsigned>> roles = {{"robot", server::kRobot},
                                                               {"expert", server::kExpert},
                                                               {"auditor", server::kAuditor},
                                                               {"admin", server::kAdmin}};
  ASSERT_GT(api_->routes().size(), 20u);
  int checked = 0;
  for (const server::Route& route : api_->routes()) {
    const std::string name = route.method + " " + route.pattern;
    const bool open = (route.roles & server::kPublic) != 0;
    for (const auto& [what, header] : bad) {
      HttpResult r = Call(route, header);
      ++checked;
      if (open) {
        EXPECT_NE(r.status, 401) << name << " with " << what;
        EXPECT_NE(r.status, 403) << name << " with " << what;
        EXPECT_NE(r.status, 0) << name << " with " << what;
        continue;
      }
      EXPECT_EQ(r.status, 401) << name << " with " << what << ": " << r.body;
      EXPECT_EQ(r.header("content-type"), "application/problem+json") << name;
      EXPECT_EQ(r.json()["type"], "/problems/unauthenticated") << name << " with " << what;
      EXPECT_FALSE(r.json()["detail"].get<std::string>().empty()) << name;
      EXPECT_EQ(r.header("www-authenticate"), "Bearer realm=\"kenning\"") << name;
    }
    for (const auto& [role, bit] : roles) {
      HttpResult r = Call(route, "Authorization: Bearer " + token(role));
      ++checked;
      const bool allowed = open || role == "admin" || (route.roles & bit) != 0;
      if (allowed) {
        EXPECT_NE(r.status, 0) << name << " as " << role << " got no answer";
        EXPECT_NE(r.status, 401) << name << " as " << role << ": " << r.body;
        EXPECT_NE(r.status, 403) << name << " as " << role << ": " << r.body;
        EXPECT_LT(r.status, 500) << name << " as " << role << ": " << r.body;
      } else {
        EXPECT_EQ(r.status, 403) << name << " as " << role << ": " << r.body;
        EXPECT_EQ(r.json()["type"], "/problems/forbidden") << name << " as " << role;
      }
    }
  }
  EXPECT_EQ(checked, static_cast<int>(api_->routes().size() * (bad.size() + roles.size())));
  EXPECT_EQ(client().Get("/healthz").status, 200);
}

TEST_F(RoleMatrixTest, FailedAttemptsFromOneAddressAreLimited) {
  const std::vector<std::string> unknown = {"Authorization: Bearer kn_guess"};
  for (int i = 0; i < 20; ++i) {
    HttpResult r = client().Request("GET", "/v1/whoami", "", unknown);
    ASSERT_EQ(r.status, 401) << "attempt " << i + 1;
  }
  HttpResult limited = client().Request("GET", "/v1/whoami", "", unknown);
  EXPECT_EQ(limited.status, 429);
  EXPECT_EQ(limited.header("content-type"), "application/problem+json");
  EXPECT_EQ(limited.json()["type"], "/problems/too-many-requests");
  // The rest of the 60 s window, rounded up.
  const int retry = std::stoi(limited.header("retry-after"));
  EXPECT_GE(retry, 1);
  EXPECT_LE(retry, 60);
  // Only failures are limited: a valid token from the same address (another
  // client behind the same gateway) is served; public routes answer too.
  EXPECT_EQ(client().Get("/v1/whoami", token("admin")).status, 200);
  EXPECT_EQ(client().Get("/healthz").status, 200);

  // The window's failures are one audit row, written when it ends (here: at
  // shutdown).
  StopServer();
  std::vector<ontology::AuditRecord> rows = AuditRows("auth.fail");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].actor, "127.0.0.1");
  EXPECT_EQ(rows[0].outcome, "resource_exhausted");
  json details = json::parse(rows[0].details_json);
  EXPECT_EQ(details["count"], 21);
  EXPECT_EQ(details["routes"], json({{"GET /v1/whoami", 21}}));
  EXPECT_EQ(details["reasons"]["rejected"], 20);
  EXPECT_EQ(details["reasons"]["limited"], 1);
}

TEST_F(RoleMatrixTest, FailedAuthenticationIsInTheAudit) {
  EXPECT_EQ(client().Get("/v1/robots").status, 401);
  EXPECT_EQ(client().Request("GET", "/v1/audit", "", {"Authorization: Bearer " + expired_}).status,
            401);
  StartServer();  // a restart ends the address's window and writes its row
  HttpResult r = client().Get("/v1/audit?action=auth.fail", token("auditor"));
  ASSERT_EQ(r.status, 200) << r.body;
  json rows = r.json()["rows"];
  ASSERT_EQ(rows.size(), 1u) << rows.dump();
  EXPECT_EQ(rows[0]["actor"], "127.0.0.1");
  EXPECT_EQ(rows[0]["role"], "anonymous");
  EXPECT_EQ(rows[0]["outcome"], "unauthenticated");
  EXPECT_EQ(rows[0]["details"]["count"], 2);
  EXPECT_EQ(rows[0]["details"]["routes"], json({{"GET /v1/audit", 1}, {"GET /v1/robots", 1}}));
  EXPECT_EQ(rows[0]["details"]["reasons"]["missing"], 1);
  EXPECT_EQ(rows[0]["details"]["reasons"]["rejected"], 1);
  // The audit never holds a token's text.
  EXPECT_EQ(r.body.find(expired_), std::string::npos);
}

}  // namespace
}  // namespace kenning::testing
