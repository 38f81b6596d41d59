// What the HTTP layer refuses before reading a body (a chunked or compressed
// body would get past the body limit), the header-count limit, and the
// client address behind a trusted reverse proxy.
#include <gtest/gtest.h>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

class HttpFramingTest : public ServerTest {
 protected:
  std::vector<std::string> Robot(std::vector<std::string> headers) {
    headers.push_back("Authorization: Bearer " + token("robot"));
    headers.push_back("Content-Type: application/json");
    return headers;
  }
  const std::string frame_ = R"({"robot":"r1","embedding":[0.1,0.2]})";
};

TEST_F(HttpFramingTest, ChunkedBodiesAreRefusedAndTheConnectionStillServes) {
  StartServer();
  HttpResult r =
      client().Request("POST", "/v1/assess", frame_, Robot({"Transfer-Encoding: chunked"}));
  EXPECT_EQ(r.status, 411);
  EXPECT_EQ(r.header("content-type"), "application/problem+json");
  EXPECT_EQ(r.json()["type"], "/problems/length-required");
  EXPECT_NE(r.json()["detail"].get<std::string>().find("Content-Length"), std::string::npos);
  EXPECT_EQ(r.header("connection"), "close");
  // The same body with a length is an ordinary frame.
  EXPECT_EQ(client().Request("POST", "/v1/assess", frame_, Robot({})).status, 200);
}

TEST_F(HttpFramingTest, CompressedBodiesAreRefused) {
  StartServer();
  for (const char* encoding : {"gzip", "deflate", "br"}) {
    HttpResult r = client().Request("POST", "/v1/assess", frame_,
                                    Robot({std::string("Content-Encoding: ") + encoding}));
    EXPECT_EQ(r.status, 415) << encoding;
    EXPECT_EQ(r.json()["type"], "/problems/unsupported-media-type") << encoding;
  }
  EXPECT_EQ(
      client().Request("POST", "/v1/assess", frame_, Robot({"Content-Encoding: identity"})).status,
      200);
}

TEST_F(HttpFramingTest, HeaderFieldsAreLimitedAtTheLimitAndOnePast) {
  server::HttpLimits http;
  http.max_headers = 30;
  StartServer({}, http);
  // curl adds Host and Accept: 2 + 28 = 30 fields is the limit, 31 is past it.
  std::vector<std::string> at, past;
  for (int i = 0; i < 28; ++i) at.push_back("X-Field-" + std::to_string(i) + ": 1");
  past = at;
  past.push_back("X-Field-28: 1");
  EXPECT_EQ(client().Request("GET", "/healthz", "", at).status, 200);
  HttpResult r = client().Request("GET", "/healthz", "", past);
  EXPECT_EQ(r.status, 431);
  EXPECT_NE(r.json()["detail"].get<std::string>().find("31 header fields; the limit is 30"),
            std::string::npos);
}

// GET /v1/whoami with `bearer` as the token and `forwarded` as X-Forwarded-For.
long Whoami(const HttpClient& client, const std::string& bearer, const std::string& forwarded) {
  return client
      .Request("GET", "/v1/whoami", "",
               {"Authorization: Bearer " + bearer, "X-Forwarded-For: " + forwarded})
      .status;
}

// 21 failed attempts limit an address's failures (RoleMatrixTest); behind a
// trusted proxy the address is the one the proxy appended, so one guessing
// client is not counted against the others.
TEST_F(HttpFramingTest, ATrustedProxysForwardedAddressIsTheClient) {
  server::HttpLimits http;
  http.trusted_proxies = {"127.0.0.1"};
  StartServer({}, http);
  const std::string claimed = "203.0.113.9, 10.0.0.1";
  for (int i = 0; i < 20; ++i) ASSERT_EQ(Whoami(client(), "kn_guess", claimed), 401);
  EXPECT_EQ(Whoami(client(), "kn_guess", claimed), 429);
  // The client's own claim (203.0.113.9) is not what counts: 10.0.0.1 is limited.
  EXPECT_EQ(Whoami(client(), "kn_guess", "10.0.0.1"), 429);
  EXPECT_EQ(Whoami(client(), "kn_guess", "10.0.0.2"), 401);
  // Only failures are limited: a valid token is served from any address.
  EXPECT_EQ(Whoami(client(), token("admin"), "10.0.0.1"), 200);
}

TEST_F(HttpFramingTest, WithoutATrustedProxyTheHeaderIsIgnored) {
  StartServer();
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(Whoami(client(), "kn_guess", "10.0.0." + std::to_string(i)), 401);
  }
  // Every attempt came from 127.0.0.1, which is now limited.
  EXPECT_EQ(Whoami(client(), "kn_guess", "10.0.0.99"), 429);
  EXPECT_EQ(Whoami(client(), token("admin"), "10.0.0.99"), 200);
}

}  // namespace
}  // namespace kenning::testing
