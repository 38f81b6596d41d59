// The limit on failed authentications, through real HTTP: only failures are
// throttled (a valid token is accepted whatever its address did), spraying
// addresses does not lift a limit, and each address's failures in a window
// are ONE audit row.
#include <gtest/gtest.h>

#include <atomic>

#include "ontology/clock.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

constexpr int64_t kStart = 1'767'225'600'000;  // 2026-01-01T00:00:00.000Z

class AuthLimitsTest : public ServerTest {
 protected:
  // A server whose failure windows run on now_ms_, behind a trusted proxy at
  // 127.0.0.1 so a test can speak from any address (X-Forwarded-For).
  void StartWithClock(size_t max_addresses = 10'000) {
    server::ApiLimits limits;
    limits.auth.clock = [this] { return now_ms_.load(); };
    limits.auth.max_addresses = max_addresses;
    server::HttpLimits http;
    http.trusted_proxies = {"127.0.0.1"};
    StartServer(limits, http);
  }
  HttpResult Whoami(const std::string& bearer, const std::string& from = "") {
    std::vector<std::string> headers;
    if (!bearer.empty()) headers.push_back("Authorization: Bearer " + bearer);
    if (!from.empty()) headers.push_back("X-Forwarded-For: " + from);
    return client().Request("GET", "/v1/whoami", "", headers);
  }
  // Every auth.fail row in the store, oldest first (pending rows written).
  std::vector<ontology::AuditRecord> FailureRows() {
    EXPECT_TRUE(api_ == nullptr || api_->state().audit->Flush().ok());
    return AuditRows("auth.fail");
  }
  std::atomic<int64_t> now_ms_{kStart};
};

TEST_F(AuthLimitsTest, ValidTokensAreAcceptedFromAnAddressThatFailedTooOften) {
  for (int i = 0; i < 20; ++i) ASSERT_EQ(Whoami("kn_stale").status, 401) << i;
  // One robot behind the gateway has a stale token; the others work on.
  HttpResult robot = Whoami(token("robot"));
  EXPECT_EQ(robot.status, 200) << robot.body;
  EXPECT_EQ(robot.json()["name"], "r1");
  EXPECT_EQ(Whoami(token("admin")).status, 200);
  // The stale token itself is refused with 429 and told when to retry.
  HttpResult limited = Whoami("kn_stale");
  EXPECT_EQ(limited.status, 429);
  EXPECT_EQ(limited.json()["type"], "/problems/too-many-requests");
  const int retry = std::stoi(limited.header("retry-after"));
  EXPECT_GE(retry, 1);
  EXPECT_LE(retry, 60);
  EXPECT_EQ(Whoami(token("expert")).status, 200);
}

TEST_F(AuthLimitsTest, RetryAfterIsTheRestOfTheWindowAndTheLimitEndsWithIt) {
  StartWithClock();
  for (int i = 0; i < 20; ++i) ASSERT_EQ(Whoami("kn_guess", "10.0.0.1").status, 401);
  now_ms_ += 45'500;  // 14.5 s of the 60 s window left: Retry-After rounds up
  HttpResult limited = Whoami("kn_guess", "10.0.0.1");
  EXPECT_EQ(limited.status, 429);
  EXPECT_EQ(limited.header("retry-after"), "15");
  EXPECT_EQ(Whoami("kn_guess", "10.0.0.2").status, 401);  // another address is not limited
  now_ms_ += 14'500;                                      // the window ends
  EXPECT_EQ(Whoami("kn_guess", "10.0.0.1").status, 401);
}

TEST_F(AuthLimitsTest, SprayingAddressesDoesNotLiftALimit) {
  StartWithClock(/*max_addresses=*/8);
  for (int i = 0; i < 20; ++i) ASSERT_EQ(Whoami("kn_guess", "10.0.0.1").status, 401);
  ASSERT_EQ(Whoami("kn_guess", "10.0.0.1").status, 429);
  // 30 more addresses: 7 fill the table, the other 23 share the overflow
  // window, whose 21st, 22nd and 23rd guesses are past the limit of 20.
  int unauthorized = 0, limited = 0;
  for (int i = 0; i < 30; ++i) {
    const long status = Whoami("kn_guess", "10.1.0." + std::to_string(i)).status;
    unauthorized += status == 401;
    limited += status == 429;
  }
  EXPECT_EQ(unauthorized, 27);
  EXPECT_EQ(limited, 3);
  EXPECT_EQ(Whoami("kn_guess", "10.0.0.1").status, 429);  // still limited
  EXPECT_EQ(Whoami("kn_guess", "10.2.0.1").status, 429);  // counted in the overflow
  EXPECT_EQ(Whoami(token("admin"), "10.2.0.1").status, 200);
  EXPECT_EQ(Whoami(token("robot"), "10.0.0.1").status, 200);
  now_ms_ += 60'000;
  EXPECT_EQ(Whoami("kn_guess", "10.0.0.1").status, 401);
  EXPECT_EQ(Whoami("kn_guess", "10.2.0.1").status, 401);
}

TEST_F(AuthLimitsTest, FailuresOfOneAddressInOneWindowAreOneAuditRow) {
  StartWithClock();
  for (int i = 0; i < 300; ++i) ASSERT_EQ(client().Get("/v1/info").status, 401) << i;
  EXPECT_TRUE(FailureRows().empty()) << "the window is still open";
  now_ms_ += 59'999;
  EXPECT_EQ(Whoami(token("admin")).status, 200);
  EXPECT_TRUE(FailureRows().empty());
  now_ms_ += 1;  // the window has ended: the next authentication writes its row
  EXPECT_EQ(Whoami(token("admin")).status, 200);
  std::vector<ontology::AuditRecord> rows = FailureRows();
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].actor, "127.0.0.1");
  EXPECT_EQ(rows[0].role, "anonymous");
  EXPECT_EQ(rows[0].entity, "address");
  EXPECT_EQ(rows[0].outcome, "unauthenticated");
  json details = json::parse(rows[0].details_json);
  EXPECT_EQ(details["count"], 300);
  EXPECT_EQ(details["routes"], json({{"GET /v1/info", 300}}));
  EXPECT_EQ(details["reasons"]["missing"], 300);
  EXPECT_EQ(details["reasons"]["limited"], 0);
  EXPECT_EQ(details["first"], "2026-01-01T00:00:00.000Z");
  EXPECT_EQ(details["last"], "2026-01-01T00:00:00.000Z");
}

TEST_F(AuthLimitsTest, OpenWindowsAreWrittenAtShutdownOneRowEach) {
  StartWithClock();
  for (int i = 0; i < 25; ++i) ASSERT_NE(Whoami("kn_guess", "10.0.0.7").status, 200);
  now_ms_ += 1'234;
  EXPECT_EQ(client().Get("/v1/robots").status, 401);  // from the proxy itself
  EXPECT_EQ(client().Get("/v1/audit", "kn_guess").status, 401);
  StopServer();
  std::vector<ontology::AuditRecord> rows = FailureRows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].actor, "10.0.0.7");
  EXPECT_EQ(rows[0].outcome, "resource_exhausted");
  json first = json::parse(rows[0].details_json);
  EXPECT_EQ(first["count"], 25);
  EXPECT_EQ(first["reasons"]["rejected"], 20);
  EXPECT_EQ(first["reasons"]["limited"], 5);
  EXPECT_EQ(rows[1].actor, "127.0.0.1");
  json second = json::parse(rows[1].details_json);
  EXPECT_EQ(second["count"], 2);
  EXPECT_EQ(second["routes"], json({{"GET /v1/audit", 1}, {"GET /v1/robots", 1}}));
  EXPECT_EQ(second["first"], "2026-01-01T00:00:01.234Z");
}

}  // namespace
}  // namespace kenning::testing
