// Several real `kenning serve` processes (replicas) on one real PostgreSQL:
// what one of them is told, the others know within a second (the service
// follows the store's change log, server/fleet_sync.h).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <map>
#include <random>
#include <thread>

#include "ontology/postgres/postgres_store.h"
#include "tests/kenning_binary.h"
#include "tests/ontology/store_backends.h"
#include "tests/server/axis_references.h"
#include "tests/server/http_client.h"
#include "tests/server/raw_socket.h"
#include "tests/server/serve_process.h"

namespace kenning::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int kDim = 64;
// What the service promises: a change on one replica is in every other
// replica's state within this long.
constexpr auto kVisibleWithin = std::chrono::seconds(1);

std::vector<float> Axis(int axis, float noise_scale, std::mt19937& random) {
  std::normal_distribution<float> noise(0.0f, noise_scale);
  std::vector<float> v(kDim);
  for (int d = 0; d < kDim; ++d) v[d] = (d == axis ? 1.0f : 0.0f) + noise(random);
  return v;
}

class FleetTest : public ontology::StoreTest {
 protected:
  void SetUp() override {
    if (!fs::exists(KenningBinary())) GTEST_SKIP() << "build the kenning executable first";
    StoreTest::SetUp();
    if (IsSkipped()) return;
    refs_ = WriteAxisReferences(work_.path(), kDim, 11);
    ASSERT_FALSE(refs_.empty());
    auto store = OpenStore();
    ASSERT_NE(store, nullptr);
    const ontology::Actor admin = ontology::LocalOperator();
    for (const char* robot : {"r1", "r2", "r3", "r4", "r5", "rb", "w0", "w1", "w2", "w3"}) {
      auto token = store->CreateToken(robot, ontology::Role::kRobot, "", admin);
      ASSERT_TRUE(token.ok());
      robots_[robot] = token->plaintext;
    }
    auto expert = store->CreateToken("alice", ontology::Role::kExpert, "", admin);
    auto auditor = store->CreateToken("audrey", ontology::Role::kAuditor, "", admin);
    ASSERT_TRUE(expert.ok() && auditor.ok());
    expert_ = expert->plaintext;
    auditor_ = auditor->plaintext;
  }

  // Starts one more replica on the test's database.
  void StartReplica(ServeProcess& replica, const std::string& name) {
    const std::vector<std::string> args = {
        "--store",    location(), "--vectors",    KENNING_TEST_DATA "/vectors/small.glove.txt",
        "--embedder", "gist",     "--references", refs_.string()};
    ASSERT_TRUE(replica.Start(args, work_.path() / (name + ".log"))) << replica.Log();
  }

  HttpResult Assess(const HttpClient& replica, const std::string& robot,
                    const std::vector<float>& embedding) const {
    return replica.Post("/v1/assess", json{{"robot", robot}, {"embedding", embedding}},
                        robots_.at(robot));
  }

  // Assesses `embedding` on `replica` every 50 ms until `done` holds for the
  // answer or `within` passes; the answer last seen.
  json AssessUntil(const HttpClient& replica, const std::string& robot,
                   const std::vector<float>& embedding, std::chrono::milliseconds within,
                   const std::function<bool(const json&)>& done, double* seconds) const {
    const auto start = Clock::now();
    json last;
    do {
      HttpResult r = Assess(replica, robot, embedding);
      EXPECT_EQ(r.status, 200) << r.body;
      last = r.json();
      if (done(last)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    } while (Clock::now() - start < within);
    *seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return last;
  }

  ontology::TempDir work_;
  fs::path refs_;
  std::map<std::string, std::string> robots_;  // robot name -> its token
  std::string expert_, auditor_;
};

TEST_P(FleetTest, WhatOneReplicaIsToldTheOthersKnowWithinASecond) {
  ServeProcess a, b;
  StartReplica(a, "a");
  StartReplica(b, "b");
  HttpClient on_a(a.port()), on_b(b.port());
  std::mt19937 random(5);

  // A's event stream, for events that happen on B (robot "rb" reports to B only).
  RawSocket stream(a.port());
  ASSERT_TRUE(stream.Send("GET /v1/events HTTP/1.1\r\nHost: kenning\r\nAuthorization: Bearer " +
                          expert_ + "\r\n\r\n"));

  // A prompt raised on A...
  const std::vector<float> place = RandomDirection(random, kDim);
  json raised = Assess(on_a, "r1", place).json();
  ASSERT_EQ(raised["action"], "ask_human") << raised.dump();
  ASSERT_EQ(raised["prompt"]["created"], true) << raised.dump();
  const int64_t prompt = raised["prompt"]["id"];
  const std::string prompt_path = "/v1/prompts/" + std::to_string(prompt);

  // ...is waited on through A while it is answered through B.
  auto waited = std::async(std::launch::async, [&] {
    HttpResult r = on_a.Request("GET", prompt_path + "?wait=20", "", HttpClient::Auth(expert_));
    return std::make_pair(r, Clock::now());
  });
  std::this_thread::sleep_for(kVisibleWithin);

  // B knows A's prompt: the same robot's next frame of that place joins it.
  json joined = Assess(on_b, "r1", place).json();
  ASSERT_TRUE(joined.contains("prompt")) << joined.dump();
  EXPECT_EQ(joined["prompt"]["id"], prompt) << joined.dump();
  EXPECT_EQ(joined["prompt"]["created"], false) << joined.dump();

  ASSERT_EQ(Assess(on_b, "rb", RandomDirection(random, kDim)).status, 200);
  HttpResult answered = on_b.Post(prompt_path + "/answer", json{{"competent", true}}, expert_);
  ASSERT_EQ(answered.status, 200) << answered.body;
  const auto answered_at = Clock::now();

  // The long-poll on A wakes with the answer given on B.
  ASSERT_EQ(waited.wait_for(std::chrono::seconds(10)), std::future_status::ready);
  auto [poll, woke_at] = waited.get();
  ASSERT_EQ(poll.status, 200) << poll.body;
  EXPECT_EQ(poll.json()["status"], "answered") << poll.body;
  EXPECT_EQ(poll.json()["answer"]["competent"], true) << poll.body;
  EXPECT_LT(woke_at - answered_at, kVisibleWithin);

  // A's memory has the answer: another robot at that place may continue.
  double seconds = 0;
  json known = AssessUntil(
      on_a, "r2", place, std::chrono::milliseconds(3000),
      [](const json& j) { return j["action"] == "continue"; }, &seconds);
  EXPECT_EQ(known["action"], "continue") << known.dump();
  EXPECT_EQ(known["competence"]["verdict"], "competent") << known.dump();
  EXPECT_LT(seconds, 1.0) << "A learnt B's answer after " << seconds << " s";

  // A statement made on B acts on A's assessments.
  std::vector<float> forest = Axis(0, 0.02f, random);
  json before = Assess(on_a, "r3", forest).json();
  EXPECT_NE(before["action"], "request_assistance") << before.dump();
  HttpResult stated =
      on_b.Post("/v1/statements", json{{"text", "not competent in forest"}}, expert_);
  ASSERT_EQ(stated.status, 201) << stated.body;
  json stopped = AssessUntil(
      on_a, "r4", forest, std::chrono::milliseconds(3000),
      [](const json& j) { return j["action"] == "request_assistance"; }, &seconds);
  EXPECT_EQ(stopped["action"], "request_assistance") << stopped.dump();
  EXPECT_TRUE(stopped["expert"]["applies"].get<bool>()) << stopped.dump();
  EXPECT_LT(seconds, 1.0) << "A applied B's statement after " << seconds << " s";

  // A's event stream carried B's events: the answer and B's robot's assessment.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::string events = stream.ReadUntilClosed(300);
  EXPECT_NE(events.find("event: prompt.answered"), std::string::npos) << events;
  EXPECT_NE(events.find("\"robot\":\"rb\""), std::string::npos) << events;

  // One audit chain, the same from both replicas.
  HttpResult verify_a = on_a.Get("/v1/audit/verify", auditor_);
  HttpResult verify_b = on_b.Get("/v1/audit/verify", auditor_);
  ASSERT_EQ(verify_a.status, 200) << verify_a.body;
  EXPECT_EQ(verify_a.json()["ok"], true) << verify_a.body;
  EXPECT_EQ(verify_b.json()["ok"], true) << verify_b.body;

  // A replica started now is ready only with the fleet's state: it knows the
  // answer and the statement at once.
  ServeProcess c;
  StartReplica(c, "c");
  HttpClient on_c(c.port());
  EXPECT_EQ(Assess(on_c, "r5", place).json()["action"], "continue");
  EXPECT_EQ(Assess(on_c, "r5", forest).json()["action"], "request_assistance");
}

// The experiences in the default skill's memory of the replica's model,
// from its /metrics; -1 when the gauge is missing.
double MemoryRows(const HttpClient& replica, const std::string& auditor) {
  const std::string text = replica.Get("/metrics", auditor).body;
  const std::string key = "kenning_memory_rows{skill=\"default\"} ";
  const size_t at = text.find(key);
  return at == std::string::npos ? -1 : std::stod(text.substr(at + key.size()));
}

// Writers on both replicas at once, each answering the prompts its frames
// raise through the other replica: afterwards both models hold every
// experience the answers made and the same statements, and the one audit
// chain verifies.
TEST_P(FleetTest, WritersOnTwoReplicasAtOnceEndInOneState) {
  ServeProcess a, b;
  StartReplica(a, "a");
  StartReplica(b, "b");
  HttpClient on_a(a.port()), on_b(b.port());
  constexpr int kWriters = 4, kRounds = 12, kStatementEvery = 4;
  std::vector<std::thread> writers;
  std::atomic<int> failures{0}, answers{0};
  std::atomic<int64_t> experiences{0};  // as the answers reported them
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&, w] {
      const HttpClient& assess_on = w % 2 == 0 ? on_a : on_b;
      const HttpClient& answer_on = w % 2 == 0 ? on_b : on_a;
      const std::string robot = "w" + std::to_string(w);
      std::mt19937 random(100 + w);
      for (int i = 0; i < kRounds; ++i) {
        HttpResult assessed = Assess(assess_on, robot, RandomDirection(random, kDim));
        json j = assessed.json();
        if (assessed.status != 200) {
          ADD_FAILURE() << assessed.body;
          ++failures;
        } else if (j.contains("prompt") && j["prompt"]["created"] == true) {
          const std::string path =
              "/v1/prompts/" + std::to_string(j["prompt"]["id"].get<int64_t>());
          HttpResult answered =
              answer_on.Post(path + "/answer", json{{"competent", i % 2 == 0}}, expert_);
          if (answered.status == 200) {
            ++answers;
            experiences += 1 + answered.json()["propagated"].get<int64_t>();
          } else {
            ADD_FAILURE() << answered.body;
            ++failures;
          }
        }
        if (i % kStatementEvery == 0 &&
            assess_on.Post("/v1/statements", json{{"text", "not competent in woods"}}, expert_)
                    .status != 201) {
          ++failures;
        }
      }
    });
  }
  for (std::thread& w : writers) w.join();
  ASSERT_EQ(failures, 0);
  ASSERT_GE(answers, kWriters);  // at least each writer's first frame asked

  const double rows = static_cast<double>(experiences.load());
  const auto until = Clock::now() + std::chrono::seconds(5);
  while (Clock::now() < until &&
         (MemoryRows(on_a, auditor_) != rows || MemoryRows(on_b, auditor_) != rows)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(MemoryRows(on_a, auditor_), rows);
  EXPECT_EQ(MemoryRows(on_b, auditor_), rows);
  // The same statements in both models: their fingerprint is in every assessment.
  std::mt19937 random(9);
  const std::vector<float> probe = RandomDirection(random, kDim);
  json from_a = Assess(on_a, "r1", probe).json(), from_b = Assess(on_b, "r2", probe).json();
  EXPECT_EQ(from_a["versions"]["knowledge"], from_b["versions"]["knowledge"]) << from_a.dump();
  const int statements = kWriters * ((kRounds + kStatementEvery - 1) / kStatementEvery);
  EXPECT_NE(from_a["versions"]["knowledge"].get<std::string>().find(std::to_string(statements) +
                                                                    " statements"),
            std::string::npos)
      << from_a.dump();
  HttpResult verified = on_b.Get("/v1/audit/verify", auditor_);
  ASSERT_EQ(verified.status, 200) << verified.body;
  EXPECT_EQ(verified.json()["ok"], true) << verified.body;
}

INSTANTIATE_TEST_SUITE_P(Backends, FleetTest, ::testing::Values(ontology::Backend::kPostgres),
                         ontology::BackendName);

}  // namespace
}  // namespace kenning::testing
