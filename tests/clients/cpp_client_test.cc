// clients/cpp against a real `kenning serve` (the built one, as a child
// process) with a 4-d reference set named with words of
// tests/data/vectors/small.glove.txt: forest around (1, 0, 0, 0), room around
// (0, 0, 0, 1). The memory starts empty, so a first frame is asked about with
// P(known) 0 by definition.

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "clients/cpp/kenning_client.h"
#include "tests/kenning_binary.h"
#include "tests/ontology/temp_dir.h"
#include "tests/server/serve_process.h"

namespace kenning {
namespace {

using client::Client;
using client::ClientOptions;
using client::Error;
using nlohmann::json;
using std::chrono::milliseconds;

// The served embedder must be the one the references name; the frames here
// are embeddings, so which embedder it is does not matter otherwise.
constexpr char kGist[] = "gist/v1:128px,pad32,fc4,4x8gabor,4x4grid,lab4x4w0.5";

class CppClientTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(testing::KenningBinary())) GTEST_SKIP() << "build kenning first";
    const auto d = dir_.path();
    std::ofstream(d / "refs.csv") << "1,0,0,0\n0.9,0.1,0,0\n1,0,0.1,0\n0,0,0,1\n0,0.1,0,0.9\n"
                                     "0,0,0.1,1\n";
    std::ofstream(d / "labels.txt") << "forest\nforest\nforest\nroom\nroom\nroom\n";
    const auto run = [](const std::string& args) {
      testing::KenningResult r = testing::RunKenning(args);
      EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.out;
      std::string out = r.out;
      while (!out.empty() && out.back() == '\n') out.pop_back();
      return out;
    };
    run("references import " + (d / "refs.csv").string() + " --labels " +
        (d / "labels.txt").string() + " -o " + (d / "refs.knref").string() +
        " --embedder-name gist --embedder-version " + kGist);
    const std::string data = (d / "data").string();
    robot_token_ = run("token create --data " + data + " --name r1 --role robot");
    expert_token_ = run("token create --data " + data + " --name alice --role expert");
    ASSERT_TRUE(
        server_.Start({"--data", data, "--references", (d / "refs.knref").string(), "--vectors",
                       KENNING_SOURCE_DIR "/tests/data/vectors/small.glove.txt", "--embedder",
                       "gist", "--max-waits-per-token", "1"},
                      d / "serve.log"))
        << server_.Log();
  }

  ClientOptions Options(const std::string& token) {
    ClientOptions o;
    o.url = "http://127.0.0.1:" + std::to_string(server_.port());
    o.token = token;
    o.robot = "r1";
    o.backoff = milliseconds(50);
    o.sleep = [this](milliseconds d) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        sleeps_.push_back(d);
      }
      std::this_thread::sleep_for(d);
    };
    return o;
  }

  ontology::TempDir dir_;
  testing::ServeProcess server_;
  std::string robot_token_, expert_token_;
  std::mutex mu_;
  std::vector<milliseconds> sleeps_;
};

TEST_F(CppClientTest, AnUnknownPlaceAsksAndTheAnswerIsWaitedFor) {
  const Client robot(Options(robot_token_)), expert(Options(expert_token_));
  const json a = robot.AssessEmbedding({0.95f, 0.05f, 0.05f, 0}, "drive");
  ASSERT_EQ(a["action"], "ask_human") << a.dump();
  EXPECT_EQ(a["known"]["p"], 0.0);
  const int64_t prompt = a["prompt"]["id"];
  // Not answered within 1 s: still pending.
  EXPECT_EQ(robot.WaitForAnswer(prompt, std::chrono::seconds(1))["status"], "pending");
  std::thread human([&] {
    std::this_thread::sleep_for(milliseconds(500));
    expert.Answer(prompt, true, "a forest road");
  });
  const auto start = std::chrono::steady_clock::now();
  const json answered = robot.WaitForAnswer(prompt, std::chrono::seconds(20));
  human.join();
  EXPECT_EQ(answered["status"], "answered") << answered.dump();
  EXPECT_TRUE(answered["answer"]["competent"].get<bool>());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10))
      << "the long-poll returned on the answer";
  // The identical frame is in the memory now; a room frame is not.
  const json batch =
      robot.AssessBatch({{{0.95f, 0.05f, 0.05f, 0}, ""}, {{0, 0.05f, 0, 0.95f}, ""}}, "drive");
  ASSERT_EQ(batch["assessments"].size(), 2u);
  EXPECT_EQ(batch["assessments"][0]["action"], "continue");
  EXPECT_EQ(batch["assessments"][1]["action"], "ask_human");
  EXPECT_TRUE(sleeps_.empty()) << "nothing was retried";
}

TEST_F(CppClientTest, ARefusalNamesTheProblemAndIsNotRetried) {
  const Client robot(Options(robot_token_));
  try {
    robot.AssessEmbedding({1, 0, 0}, "drive");  // 3 of 4 dimensions
    FAIL() << "a 3-d frame was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_NE(e.detail().find("dimension"), std::string::npos) << e.what();
  }
  try {
    robot.WaitForAnswer(999999);
    FAIL() << "an unknown prompt was found";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), 404);
    EXPECT_EQ(e.type(), "/problems/not-found");
  }
  const Client stranger(Options("kn_not_a_token"));
  try {
    stranger.AssessEmbedding({1, 0, 0, 0});
    FAIL() << "an unknown token was served";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), 401);
  }
  EXPECT_TRUE(sleeps_.empty()) << "refusals are not retried";
}

TEST_F(CppClientTest, A429IsRetriedAfterTheServersRetryAfter) {
  // One wait per token (--max-waits-per-token 1): a second concurrent wait
  // is 429 with Retry-After: 5 (docs/api.md); the client sleeps that long
  // (its own backoff would be 50 ms) and then gets in, the first wait over.
  const Client robot(Options(robot_token_));
  const int64_t prompt = robot.AssessEmbedding({0, 0, 0.05f, 0.95f})["prompt"]["id"];
  std::thread first([&] { robot.WaitForAnswer(prompt, std::chrono::seconds(2)); });
  std::this_thread::sleep_for(milliseconds(500));
  const json second = robot.WaitForAnswer(prompt, std::chrono::seconds(1));
  first.join();
  EXPECT_EQ(second["status"], "pending");
  std::lock_guard<std::mutex> lock(mu_);
  ASSERT_EQ(sleeps_.size(), 1u);
  EXPECT_EQ(sleeps_[0], milliseconds(5000));
}

TEST_F(CppClientTest, NoAnswerIsRetriedWithGrowingBackoffThenNamed) {
  ClientOptions o = Options(robot_token_);
  server_.Kill();
  o.attempts = 3;
  const Client robot(o);
  try {
    robot.AssessEmbedding({1, 0, 0, 0});
    FAIL() << "a stopped server answered";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), 0);
    EXPECT_EQ(e.type(), "unreachable");
  }
  // Three tries, two waits: 50 ms and 100 ms, each ±25%.
  ASSERT_EQ(sleeps_.size(), 2u);
  EXPECT_GE(sleeps_[0].count(), 37);
  EXPECT_LE(sleeps_[0].count(), 63);
  EXPECT_GE(sleeps_[1].count(), 75);
  EXPECT_LE(sleeps_[1].count(), 125);
}

}  // namespace
}  // namespace kenning
