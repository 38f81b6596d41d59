// Prompt long-polls and event streams hold a connection thread each: they
// must end when their client leaves, one token may hold only a few, and all
// of them together never the threads that other requests need.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "tests/server/raw_socket.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using Clock = std::chrono::steady_clock;

class WaitsTest : public ServerTest {
 protected:
  // A pending prompt of robot r1 (a frame far from every memory).
  int64_t Prompt(const std::string& session = "drive-1") {
    HttpResult r = AssessAt(0.2f, 0.2f, session);
    EXPECT_EQ(r.status, 200) << r.body;
    return r.json()["prompt"]["id"];
  }
  // Opens a long-poll on `prompt` over its own connection.
  std::unique_ptr<RawSocket> LongPoll(int64_t prompt, const std::string& bearer) {
    auto s = std::make_unique<RawSocket>(port_);
    EXPECT_TRUE(s->Send("GET /v1/prompts/" + std::to_string(prompt) +
                        "?wait=60 HTTP/1.1\r\nHost: kenning\r\nAuthorization: Bearer " + bearer +
                        "\r\n\r\n"));
    return s;
  }
  std::unique_ptr<RawSocket> EventStream(const std::string& bearer) {
    auto s = std::make_unique<RawSocket>(port_);
    EXPECT_TRUE(s->Send("GET /v1/events HTTP/1.1\r\nHost: kenning\r\nAuthorization: Bearer " +
                        bearer + "\r\n\r\n"));
    return s;
  }
  // Waits (up to `seconds`) until the server holds `n` waits; false otherwise.
  bool HoldsWaits(size_t n, int seconds = 20) {
    const auto deadline = Clock::now() + std::chrono::seconds(seconds);
    while (api_->state().waits->active() != n && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return api_->state().waits->active() == n;
  }
  std::string NewToken(const std::string& name, ontology::Role role) {
    auto t = store_->CreateToken(name, role, "", ontology::LocalOperator());
    EXPECT_TRUE(t.ok()) << t.status().ToString();
    return t->plaintext;
  }
};

// A long-poll asks for 60 s; its client leaves after it is held. The server
// lets go of it within its one-second check, long before the 60 s.
TEST_F(WaitsTest, ALongPollEndsWhenItsClientLeaves) {
  const int64_t prompt = Prompt();
  auto poll = LongPoll(prompt, token("robot"));
  ASSERT_TRUE(HoldsWaits(1));
  EXPECT_EQ(api_->state().prompt_watch.waiters(), 1u);
  poll->Close();
  // Within 10 s: far more than the one-second check, far less than the wait.
  EXPECT_TRUE(HoldsWaits(0, 10)) << "the wait outlived its client";
  EXPECT_EQ(api_->state().prompt_watch.waiters(), 0u);
}

TEST_F(WaitsTest, AnEventStreamEndsWhenItsClientLeaves) {
  auto stream = EventStream(token("expert"));
  ASSERT_TRUE(HoldsWaits(1));
  EXPECT_NE(stream->ReadResponse(200).find("text/event-stream"), std::string::npos);
  stream->Close();
  // Within 10 s: before the 15 s keep-alive comment would notice by failing.
  EXPECT_TRUE(HoldsWaits(0, 10)) << "the stream outlived its client";
}

// The answer reaches a held long-poll, which answers it as JSON.
TEST_F(WaitsTest, AHeldLongPollReturnsTheAnswer) {
  const int64_t prompt = Prompt();
  auto poll = LongPoll(prompt, token("robot"));
  ASSERT_TRUE(HoldsWaits(1));
  ASSERT_EQ(client()
                .Post("/v1/prompts/" + std::to_string(prompt) + "/answer", {{"competent", false}},
                      token("expert"))
                .status,
            200);
  const std::string response = poll->ReadResponse(20000);
  ASSERT_EQ(FirstStatus(response), 200) << response;
  const size_t body = response.find("\r\n\r\n");
  ASSERT_NE(body, std::string::npos);
  // One chunk: "<hex length>\r\n<json>\r\n0\r\n\r\n".
  const size_t json_at = response.find("\r\n", body + 4) + 2;
  const size_t json_end = response.find("\r\n", json_at);
  nlohmann::json j = nlohmann::json::parse(response.substr(json_at, json_end - json_at));
  EXPECT_EQ(j["id"], prompt);
  EXPECT_EQ(j["status"], "answered");
  EXPECT_EQ(j["answer"]["competent"], false);
  // Given back before the answer was written, so no polling here: a client
  // that has read the answer may open its next wait at once.
  EXPECT_EQ(api_->state().waits->active(), 0u);
}

// A robot with one wait per token polls in a loop: each wait that ends
// (here after its 1 s) makes room for the next, which is never refused.
TEST_F(WaitsTest, AWaitThatEndedMakesRoomForTheNextAtOnce) {
  server::ApiLimits limits;
  limits.max_waits_per_token = 1;
  StartServer(limits);
  const int64_t prompt = Prompt();
  for (int round = 0; round < 3; ++round) {
    HttpResult r =
        client().Get("/v1/prompts/" + std::to_string(prompt) + "?wait=1", token("robot"));
    ASSERT_EQ(r.status, 200) << "round " << round << ": " << r.body;
    EXPECT_EQ(r.json()["status"], "pending");
    EXPECT_EQ(api_->state().waits->active(), 0u) << "round " << round;
  }
}

// Past its own limit a token gets 429 with Retry-After; another token is
// not affected, and once one wait ends the first may open another.
TEST_F(WaitsTest, OneTokenHoldsAtMostItsWaits) {
  server::ApiLimits limits;
  limits.max_waits_per_token = 2;
  StartServer(limits);
  const int64_t prompt = Prompt();
  auto a = LongPoll(prompt, token("robot"));
  auto b = EventStream(token("expert"));
  auto c = LongPoll(prompt, token("robot"));
  ASSERT_TRUE(HoldsWaits(3));
  HttpResult past =
      client().Get("/v1/prompts/" + std::to_string(prompt) + "?wait=60", token("robot"));
  EXPECT_EQ(past.status, 429) << past.body;
  EXPECT_EQ(past.json()["type"], "/problems/too-many-requests");
  EXPECT_EQ(past.header("retry-after"), "5");
  EXPECT_NE(past.json()["detail"].get<std::string>().find("already holds 2"), std::string::npos);
  // Without wait= nothing is held: still answered.
  EXPECT_EQ(client().Get("/v1/prompts/" + std::to_string(prompt), token("robot")).status, 200);
  // The expert holds one of its two.
  auto d = EventStream(token("expert"));
  ASSERT_TRUE(HoldsWaits(4));
  a->Close();
  ASSERT_TRUE(HoldsWaits(3));
  auto e = LongPoll(prompt, token("robot"));
  EXPECT_TRUE(HoldsWaits(4));
}

// With 16 connection threads, waits may hold 12 (three quarters): the 13th
// gets 503, and /healthz and assessments are still answered by the other
// threads. Without the bound, 16 waits would leave no thread to answer.
TEST_F(WaitsTest, WaitsNeverTakeTheThreadsOtherRequestsNeed) {
  const int64_t prompt = Prompt();
  ASSERT_EQ(api_->state().waits->total(), 12u);
  std::vector<std::unique_ptr<RawSocket>> held;
  for (int i = 0; i < 12; ++i) {
    const std::string name = "watcher-" + std::to_string(i);
    const std::string bearer = NewToken(name, ontology::Role::kExpert);
    held.push_back(i % 2 ? EventStream(bearer) : LongPoll(prompt, bearer));
  }
  ASSERT_TRUE(HoldsWaits(12));
  HttpResult full = client().Get("/v1/events", NewToken("one-more", ontology::Role::kExpert));
  EXPECT_EQ(full.status, 503) << full.body;
  EXPECT_EQ(full.json()["type"], "/problems/unavailable");
  EXPECT_FALSE(full.header("retry-after").empty());
  EXPECT_EQ(client().Get("/healthz").status, 200);
  EXPECT_EQ(AssessAt(0.2f, 0.3f).status, 200);
}

}  // namespace
}  // namespace kenning::testing
