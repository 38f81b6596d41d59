// The documented nginx front (docs/deploy/nginx.conf, run as it is with only
// its ports and file paths replaced) in front of a real kenning: the framing
// kenning refuses is refused at the front too, so a smuggled request never
// reaches an upstream connection that other clients share.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "tests/server/raw_socket.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

namespace fs = std::filesystem;

constexpr const char* kNginx = "/usr/sbin/nginx";

// A free TCP port on 127.0.0.1 (bound to port 0, read, released).
int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t size = sizeof(addr);
  int port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &size) == 0) {
    port = ntohs(addr.sin_port);
  }
  close(fd);
  return port;
}

class NginxFrontTest : public ServerTest {
 protected:
  void SetUp() override {
    if (access(kNginx, X_OK) != 0) GTEST_SKIP() << "nginx is not installed (apt-get install nginx)";
    ServerTest::SetUp();
    const fs::path work = dir_ / "nginx";
    fs::create_directories(work);
    std::ifstream in(std::string(KENNING_SOURCE_DIR) + "/docs/deploy/nginx.conf");
    std::stringstream conf;
    conf << in.rdbuf();
    front_port_ = FreePort();
    std::string text = conf.str();
    text = std::regex_replace(text, std::regex("/run/nginx.pid"), (work / "nginx.pid").string());
    text = std::regex_replace(text, std::regex("/var/log/nginx/"), work.string() + "/");
    text = std::regex_replace(text, std::regex("listen 80;"),
                              "listen 127.0.0.1:" + std::to_string(front_port_) + ";");
    text = std::regex_replace(text, std::regex("server 127\\.0\\.0\\.1:8080"),
                              "server 127.0.0.1:" + std::to_string(port_));
    std::ofstream(work / "nginx.conf") << text;
    nginx_ = fork();
    if (nginx_ == 0) {
      const std::string prefix = work.string() + "/", file = (work / "nginx.conf").string();
      execl(kNginx, kNginx, "-p", prefix.c_str(), "-c", file.c_str(), "-g", "daemon off;",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    // Ready once it answers; 20 s at most.
    for (int i = 0;
         i < 2000 && client_at_front().Request("GET", "/healthz", "", {}, 200).status != 200; ++i) {
      usleep(10000);
    }
    ASSERT_EQ(client_at_front().Request("GET", "/healthz").status, 200)
        << "nginx did not start; see " << work.string();
  }
  void TearDown() override {
    if (nginx_ > 0) {
      kill(nginx_, SIGTERM);
      waitpid(nginx_, nullptr, 0);
    }
    ServerTest::TearDown();
  }
  HttpClient client_at_front() const { return HttpClient(front_port_); }

  int front_port_ = 0;
  pid_t nginx_ = -1;
};

TEST_F(NginxFrontTest, AGetWithABodyIsRefusedAtTheFrontAndNeverReachesKenning) {
  const std::string smuggled =
      "GET /v1/whoami HTTP/1.1\r\nHost: kenning\r\nAuthorization: Bearer " + token("admin") +
      "\r\n\r\n";
  const size_t probes = Received("GET", "/healthz");
  RawSocket s(front_port_);
  ASSERT_TRUE(s.Send("GET /healthz HTTP/1.1\r\nHost: kenning\r\nContent-Length: " +
                     std::to_string(smuggled.size()) + "\r\n\r\n"));
  const std::string first = s.ReadResponse(3000);
  EXPECT_EQ(FirstStatus(first), 400) << first;
  EXPECT_NE(first.find("/problems/bad-request"), std::string::npos) << first;
  // nginx's answer, not kenning's: the request went no further.
  EXPECT_NE(first.find("a GET, HEAD or OPTIONS request declares a body"), std::string::npos)
      << first;
  s.Send(smuggled);
  const std::string rest = s.ReadUntilClosed(3000);
  EXPECT_EQ(CountResponses(rest), 0) << rest;
  EXPECT_EQ(Received("GET", "/v1/whoami"), 0u);
  EXPECT_EQ(Received("GET", "/healthz"), probes);
}

TEST_F(NginxFrontTest, ABodyMethodWithoutALengthIsRefusedAtTheFront) {
  RawSocket s(front_port_);
  ASSERT_TRUE(s.Send("POST /v1/assess HTTP/1.1\r\nHost: kenning\r\nAuthorization: Bearer " +
                     token("robot") + "\r\n\r\n"));
  const std::string r = s.ReadResponse(3000);
  EXPECT_EQ(FirstStatus(r), 411) << r;
  EXPECT_NE(r.find("/problems/length-required"), std::string::npos) << r;
  EXPECT_NE(r.find("Send the request with a Content-Length header"), std::string::npos) << r;
  EXPECT_EQ(Received("POST", "/v1/assess"), 0u);
}

// The front passes what kenning serves: a frame, and a DELETE with no body.
TEST_F(NginxFrontTest, OrdinaryRequestsPassTheFront) {
  HttpResult r = client_at_front().Post(
      "/v1/assess", {{"robot", "r1"}, {"session", "s"}, {"embedding", {0.2, 0.2}}}, token("robot"));
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(client_at_front().Delete("/v1/statements/999?version=1", token("admin")).status, 404);
}

}  // namespace
}  // namespace kenning::testing
