// Request framing that cpp-httplib 0.11.4 would get wrong on its own: a body
// on a request that takes none is parsed as the next request (smuggling
// behind a proxy that shares its upstream connections), a body without a
// length is read to the end of the stream. Each refusal must close the
// connection, so whatever the client sends after it is never served.
#include <gtest/gtest.h>

#include "tests/server/raw_socket.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

class HttpSmugglingTest : public ServerTest {
 protected:
  // A whole request that, smuggled, would be answered as a second response.
  std::string Whoami() {
    return "GET /v1/whoami HTTP/1.1\r\nHost: kenning\r\nAuthorization: Bearer " + token("admin") +
           "\r\n\r\n";
  }
  static constexpr int kTimeoutMs = 3000;
};

// The request of the report: the headers of GET /healthz with a length, and
// the body, a moment later, a whole request with an admin token.
TEST_F(HttpSmugglingTest, AGetWithABodySentLaterGetsOneResponseAndTheBodyIsNeverServed) {
  RawSocket s(port_);
  ASSERT_TRUE(s.connected());
  const std::string body = Whoami();
  ASSERT_TRUE(s.Send("GET /healthz HTTP/1.1\r\nHost: kenning\r\nContent-Length: " +
                     std::to_string(body.size()) + "\r\n\r\n"));
  const std::string first = s.ReadResponse(kTimeoutMs);
  EXPECT_EQ(FirstStatus(first), 400) << first;
  EXPECT_NE(first.find("/problems/bad-request"), std::string::npos) << first;
  EXPECT_NE(first.find("GET requests carry no body"), std::string::npos) << first;
  EXPECT_NE(first.find("Connection: close"), std::string::npos) << first;
  s.Send(body);  // may fail: the server has closed
  const std::string rest = s.ReadUntilClosed(kTimeoutMs);
  EXPECT_EQ(CountResponses(rest), 0) << rest;
  EXPECT_TRUE(s.closed());
  EXPECT_EQ(Received("GET", "/v1/whoami"), 0u);
  EXPECT_EQ(Received("GET", "/healthz"), 0u);
}

TEST_F(HttpSmugglingTest, AGetWithItsBodyInOneWriteGetsOneResponse) {
  RawSocket s(port_);
  const std::string body = Whoami();
  ASSERT_TRUE(s.Send("GET /healthz HTTP/1.1\r\nHost: kenning\r\nContent-Length: " +
                     std::to_string(body.size()) + "\r\n\r\n" + body));
  const std::string all = s.ReadUntilClosed(kTimeoutMs);
  EXPECT_EQ(CountResponses(all), 1) << all;
  EXPECT_EQ(FirstStatus(all), 400) << all;
  EXPECT_TRUE(s.closed());
  EXPECT_EQ(Received("GET", "/v1/whoami"), 0u);
}

TEST_F(HttpSmugglingTest, EveryMethodWithoutABodyRefusesOneAndCloses) {
  const std::string body = Whoami();
  for (const std::string method : {"GET", "HEAD", "OPTIONS"}) {
    for (const std::string& framing : {"Content-Length: " + std::to_string(body.size()),
                                       std::string("Transfer-Encoding: chunked")}) {
      RawSocket s(port_);
      const std::string sent = framing.rfind("Transfer", 0) == 0
                                   ? std::to_string(body.size()) + "\r\n" + body + "\r\n0\r\n\r\n"
                                   : body;
      ASSERT_TRUE(
          s.Send(method + " /healthz HTTP/1.1\r\nHost: kenning\r\n" + framing + "\r\n\r\n" + sent));
      const std::string all = s.ReadUntilClosed(kTimeoutMs);
      EXPECT_EQ(CountResponses(all), 1) << method << " " << framing << "\n" << all;
      EXPECT_EQ(FirstStatus(all), 400) << method << " " << framing;
      EXPECT_TRUE(s.closed()) << method << " " << framing;
    }
  }
  EXPECT_EQ(Received("GET", "/v1/whoami"), 0u);
}

// A zero length is no body: such requests are served, and the connection
// stays open for the next one.
TEST_F(HttpSmugglingTest, AGetWithLengthZeroIsServedAndKeepsTheConnection) {
  RawSocket s(port_);
  ASSERT_TRUE(s.Send("GET /healthz HTTP/1.1\r\nHost: kenning\r\nContent-Length: 0\r\n\r\n"));
  EXPECT_EQ(FirstStatus(s.ReadResponse(kTimeoutMs)), 200);
  ASSERT_TRUE(s.Send(Whoami()));
  const std::string second = s.ReadResponse(kTimeoutMs);
  EXPECT_EQ(FirstStatus(second), 200) << second;
  EXPECT_NE(second.find("\"role\":\"admin\""), std::string::npos) << second;
  EXPECT_FALSE(s.closed());
}

// Without a length the library would read the body to the end of the
// stream: the client below keeps its end open, and the read timeout is far
// beyond the client's, so only an answer that reads nothing arrives in time.
TEST_F(HttpSmugglingTest, ABodyMethodWithoutALengthIsRefusedWithoutReadingToTheEnd) {
  server::HttpLimits http;
  http.read_timeout_s = 60;
  StartServer({}, http);
  for (const std::string method : {"POST", "PUT", "PATCH"}) {
    RawSocket s(port_);
    ASSERT_TRUE(s.Send(method + " /v1/statements/1 HTTP/1.1\r\nHost: kenning\r\n" +
                       "Authorization: Bearer " + token("admin") + "\r\n\r\n" + Whoami()));
    const std::string all = s.ReadUntilClosed(kTimeoutMs);
    EXPECT_EQ(CountResponses(all), 1) << method << "\n" << all;
    EXPECT_EQ(FirstStatus(all), 411) << method << "\n" << all;
    EXPECT_NE(all.find("Content-Length: 0"), std::string::npos) << method;
    EXPECT_TRUE(s.closed()) << method;
  }
  EXPECT_EQ(Received("GET", "/v1/whoami"), 0u);
}

// A DELETE with neither Content-Length nor Transfer-Encoding has no body
// (RFC 9112 section 6.3; curl and browsers send it so): it is answered at
// once, without waiting for the end of the stream, and what follows on the
// connection is the next request.
TEST_F(HttpSmugglingTest, ADeleteWithoutALengthHasNoBodyAndIsAnsweredAtOnce) {
  server::HttpLimits http;
  http.read_timeout_s = 60;
  StartServer({}, http);
  RawSocket s(port_);
  ASSERT_TRUE(
      s.Send("DELETE /v1/statements/999?version=1 HTTP/1.1\r\nHost: kenning\r\n"
             "Authorization: Bearer " +
             token("admin") + "\r\n\r\n"));
  const std::string first = s.ReadResponse(kTimeoutMs);
  EXPECT_EQ(FirstStatus(first), 404) << first;
  EXPECT_EQ(Received("DELETE", "/v1/statements/999"), 1u);
  ASSERT_TRUE(s.Send(Whoami()));
  EXPECT_EQ(FirstStatus(s.ReadResponse(kTimeoutMs)), 200);
  EXPECT_FALSE(s.closed());
}

TEST_F(HttpSmugglingTest, TwoOrMalformedLengthsAreRefused) {
  for (const std::string& lengths :
       {std::string("Content-Length: 2\r\nContent-Length: 40"), std::string("Content-Length: 2x"),
        std::string("Content-Length: -1")}) {
    RawSocket s(port_);
    ASSERT_TRUE(s.Send("POST /v1/assess HTTP/1.1\r\nHost: kenning\r\n" + lengths + "\r\n\r\n{}" +
                       Whoami()));
    const std::string all = s.ReadUntilClosed(kTimeoutMs);
    EXPECT_EQ(CountResponses(all), 1) << lengths << "\n" << all;
    EXPECT_EQ(FirstStatus(all), 400) << lengths;
    EXPECT_NE(all.find("exactly one Content-Length"), std::string::npos) << lengths;
  }
  EXPECT_EQ(Received("GET", "/v1/whoami"), 0u);
}

TEST_F(HttpSmugglingTest, ADeleteWithLengthZeroIsServed) {
  HttpResult r = client().Request("DELETE", "/v1/statements/999", "",
                                  {"Authorization: Bearer " + token("admin"), "Content-Length: 0"});
  EXPECT_NE(r.status, 411);
  EXPECT_NE(r.status, 400);
}

// "/v1/events/" and "//v1/events" once matched "/v1/events", and so missed
// the front's per-location limits; a resource has one spelling.
TEST_F(HttpSmugglingTest, PathsWithEmptySegmentsRouteNowhere) {
  for (const std::string path :
       {"/v1/events/", "//v1/events", "/v1//events", "/v1/prompts/1/", "/healthz/"}) {
    HttpResult r = client().Get(path, token("expert"));
    EXPECT_EQ(r.status, 404) << path;
    EXPECT_EQ(r.json()["type"], "/problems/not-found") << path;
    EXPECT_NE(r.json()["detail"].get<std::string>().find("trailing slash"), std::string::npos)
        << path;
  }
  HttpResult r = client().Get("/v1/prompts/1/", token("expert"));
  EXPECT_NE(r.json()["detail"].get<std::string>().find("did you mean /v1/prompts/1?"),
            std::string::npos);
  EXPECT_EQ(client().Get("/healthz").status, 200);
}

}  // namespace
}  // namespace kenning::testing
