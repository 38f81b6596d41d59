// The paper's scenario over HTTP in the toy world (tests/server/server_fixture.h).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

TEST_F(ServerTest, UnknownPlaceAsksThenAnAnswerMakesSimilarFramesKnown) {
  HttpResult first = AssessAt(0.2f, 0.2f);
  ASSERT_EQ(first.status, 200) << first.body;
  nlohmann::json a = first.json();
  // Empty memory: P(known) = 0 by definition, nobody knows, so it asks.
  EXPECT_EQ(a["known"]["p"], 0.0);
  EXPECT_TRUE(a["known"]["nearest"].is_null());
  EXPECT_EQ(a["action"], "ask_human");
  EXPECT_EQ(a["competence"]["verdict"], "unknown");
  ASSERT_TRUE(a.contains("prompt"));
  const int64_t prompt = a["prompt"]["id"];
  EXPECT_TRUE(a["prompt"]["created"].get<bool>());
  EXPECT_EQ(a["method"], "default");

  HttpResult answer = client().Post("/v1/prompts/" + std::to_string(prompt) + "/answer",
                                    {{"competent", true}}, token("expert"));
  ASSERT_EQ(answer.status, 200) << answer.body;
  EXPECT_EQ(answer.json()["prompt"]["status"], "answered");
  EXPECT_EQ(answer.json()["prompt"]["answer"]["by"], "alice");

  // The same place again: the memory knows it and the robot is competent there.
  nlohmann::json again = AssessAt(0.25f, 0.2f).json();
  EXPECT_GT(again["known"]["p"].get<double>(), 0.5);
  EXPECT_EQ(again["competence"]["verdict"], "competent");
  EXPECT_EQ(again["action"], "continue");
  EXPECT_FALSE(again.contains("prompt"));

  // A different environment (the kitchen): unknown again, a new prompt.
  nlohmann::json kitchen = AssessAt(0.2f, 6.2f).json();
  EXPECT_EQ(kitchen["action"], "ask_human");
  const int64_t second = kitchen["prompt"]["id"];
  EXPECT_NE(second, prompt);
  ASSERT_EQ(client()
                .Post("/v1/prompts/" + std::to_string(second) + "/answer",
                      {{"competent", false}, {"comment", "spills"}}, token("expert"))
                .status,
            200);
  nlohmann::json known_bad = AssessAt(0.25f, 6.2f).json();
  EXPECT_EQ(known_bad["competence"]["verdict"], "incompetent");
  EXPECT_EQ(known_bad["action"], "request_assistance");
  EXPECT_LT(known_bad["competence"]["p"].get<double>(), -0.5);
}

TEST_F(ServerTest, AnsweringTwiceIsAConflict) {
  const int64_t prompt = AssessAt(0.2f, 0.2f).json()["prompt"]["id"];
  const std::string path = "/v1/prompts/" + std::to_string(prompt) + "/answer";
  ASSERT_EQ(client().Post(path, {{"competent", true}}, token("expert")).status, 200);
  HttpResult twice = client().Post(path, {{"competent", false}}, token("expert"));
  EXPECT_EQ(twice.status, 409);
  EXPECT_EQ(twice.header("content-type"), "application/problem+json");
  EXPECT_EQ(twice.json()["type"], "/problems/conflict");
}

TEST_F(ServerTest, ExpertStatementAboutNatureSendsForestFramesToAssistance) {
  auto s = store_->CreateStatement({ontology::Polarity::kNotCompetent, "nature", "", {}, "", ""},
                                   {"alice", "expert"});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_TRUE(service_->ReloadKnowledge().ok());
  nlohmann::json forest = AssessAt(6.2f, 0.2f).json();
  EXPECT_EQ(forest["action"], "request_assistance") << forest.dump();
  EXPECT_EQ(forest["expert"]["explanation"]["environment"], "forest");
  // Entirely forest; the words give forest the calibrated weight 0.3725
  // (tests/server/knowledge_api_test.cc works it out), above the threshold.
  EXPECT_NEAR(forest["expert"]["p_incompetent"].get<double>(), 0.3725, 2e-3);
  // The explanation adds up: visual × semantic = p, the terms sum to p.
  const nlohmann::json& e = forest["expert"]["explanation"];
  EXPECT_EQ(e["rule"], "sum");
  EXPECT_NEAR(e["visual"].get<double>() * e["semantic"].get<double>(), e["p"].get<double>(), 1e-9);
  double sum = 0;
  for (const auto& t : e["terms"]) sum += t["visual"].get<double>() * t["semantic"].get<double>();
  EXPECT_NEAR(sum, e["p"].get<double>(), 1e-3);  // terms below 0.001 are left out
  EXPECT_EQ(e["terms"][0]["environment"], "forest");
  // An office view is far from the forest: the statement does not apply.
  nlohmann::json office = AssessAt(0.2f, 0.2f).json();
  EXPECT_LT(office["expert"]["p_incompetent"].get<double>(), 0.3);
}

// The expert answers while the robot's long-poll waits (the server watches
// the prompt for it), and the poll returns the answer.
TEST_F(ServerTest, RobotWaitsForTheAnswerWithALongPoll) {
  const int64_t prompt = AssessAt(0.2f, 0.2f).json()["prompt"]["id"];
  const std::string path = "/v1/prompts/" + std::to_string(prompt);
  std::atomic<bool> returned{false};
  HttpResult waited;
  std::thread robot([&] {
    waited = client().Get(path + "?wait=60", token("robot"));
    returned = true;
  });
  const server::PromptWatch& watch = api_->state().prompt_watch;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (watch.waiters() == 0 && !returned && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::yield();
  }
  EXPECT_EQ(watch.waiters(), 1u) << "the long-poll is not waiting";
  EXPECT_FALSE(returned.load()) << "the poll returned before the answer: " << waited.body;
  EXPECT_EQ(client().Post(path + "/answer", {{"competent", true}}, token("expert")).status, 200);
  robot.join();
  ASSERT_EQ(waited.status, 200) << waited.body;
  EXPECT_EQ(waited.json()["status"], "answered");
  EXPECT_EQ(waited.json()["answer"]["competent"], true);
}

TEST_F(ServerTest, BatchAnswersFramesInOrder) {
  nlohmann::json body = {{"robot", "r1"},
                         {"session", "s"},
                         {"frames", {{{"embedding", {0.2, 0.2}}}, {{"embedding", {0.3, 0.2}}}}}};
  HttpResult r = client().Post("/v1/assess/batch", body, token("robot"));
  ASSERT_EQ(r.status, 200) << r.body;
  nlohmann::json list = r.json()["assessments"];
  ASSERT_EQ(list.size(), 2u);
  // The first raised a prompt; the second is near it and joins it.
  EXPECT_TRUE(list[0]["prompt"]["created"].get<bool>());
  EXPECT_EQ(list[1]["prompt"]["id"], list[0]["prompt"]["id"]);
  EXPECT_FALSE(list[1]["prompt"]["created"].get<bool>());
}

TEST_F(ServerTest, MetricsCountTheReferenceScans) {
  const std::string before = client().Get("/metrics", token("auditor")).body;
  const double scans = MetricValue(before, "kenning_reference_scans_total");
  const double passes = MetricValue(before, "kenning_reference_scan_passes_total");
  ASSERT_GE(scans, 0) << before;
  ASSERT_GE(passes, 0) << before;
  for (double x : {0.2, 0.25, 0.3}) {
    ASSERT_EQ(client()
                  .Post("/v1/assess", {{"robot", "r1"}, {"embedding", {x, 0.2}}}, token("robot"))
                  .status,
              200);
  }
  // One scan of the reference images per frame; one at a time, one pass each.
  const std::string after = client().Get("/metrics", token("auditor")).body;
  EXPECT_EQ(MetricValue(after, "kenning_reference_scans_total"), scans + 3) << after;
  EXPECT_EQ(MetricValue(after, "kenning_reference_scan_passes_total"), passes + 3) << after;
  EXPECT_NE(after.find("# TYPE kenning_reference_scans_total counter\n"), std::string::npos);
  // Nothing answered, so no memory to index.
  EXPECT_EQ(MetricValue(after, "kenning_memory_index_builds_total"), 0) << after;
  EXPECT_EQ(MetricValue(after, "kenning_memory_index_failures_total"), 0) << after;
}

// Each session with an answer or a confidently known frame keeps one endpoint
// for propagation (ServiceOptions::max_sessions bounds them).
TEST_F(ServerTest, MetricsCountTheSessionsKept) {
  auto sessions = [&] {
    return MetricValue(client().Get("/metrics", token("auditor")).body, "kenning_sessions");
  };
  auto assess = [&](float x, const std::string& session) {
    return client().Post("/v1/assess",
                         {{"robot", "r1"}, {"session", session}, {"embedding", {x, 0.2f}}},
                         token("robot"));
  };
  EXPECT_EQ(sessions(), 0);
  HttpResult first = assess(0.2f, "drive-1");
  ASSERT_EQ(first.status, 200) << first.body;
  // Unknown: nothing to propagate from yet, but the session's last action is
  // kept (a stop may hold at its next frame, MethodConfig::stop_hold).
  EXPECT_EQ(sessions(), 1);
  const int64_t prompt = first.json()["prompt"]["id"];
  ASSERT_EQ(client()
                .Post("/v1/prompts/" + std::to_string(prompt) + "/answer", {{"competent", true}},
                      token("expert"))
                .status,
            200);
  EXPECT_EQ(sessions(), 1);
  ASSERT_EQ(assess(0.25f, "drive-2").json()["competence"]["verdict"], "competent");
  EXPECT_EQ(sessions(), 2);
  ASSERT_EQ(assess(0.25f, "drive-1").json()["competence"]["verdict"], "competent");
  EXPECT_EQ(sessions(), 2);
}

TEST_F(ServerTest, BatchWithOneBadFrameAssessesNone) {
  // The second frame has three numbers in a 2-d space.
  nlohmann::json body = {
      {"robot", "r1"},
      {"session", "bad-batch"},
      {"frames", {{{"embedding", {0.2, 0.2}}}, {{"embedding", {0.3, 0.2, 0.1}}}}}};
  HttpResult r = client().Post("/v1/assess/batch", body, token("robot"));
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(r.json()["field"], "frames[1].embedding");
  EXPECT_NE(r.json()["detail"].get<std::string>().find("no frame of this batch was assessed"),
            std::string::npos)
      << r.body;
  // Nothing of the first frame was kept: no prompt, no timeline point.
  HttpResult prompts = client().Get("/v1/prompts?robot=r1", token("expert"));
  ASSERT_EQ(prompts.status, 200) << prompts.body;
  EXPECT_TRUE(prompts.json()["prompts"].empty()) << prompts.body;
  HttpResult timeline = client().Get("/v1/robots/r1/timeline", token("auditor"));
  EXPECT_EQ(timeline.status, 404) << timeline.body;  // the robot has not reported

  // A frame of another robot is refused the same way.
  body["frames"] = {{{"embedding", {0.2, 0.2}}}, {{"robot", "r2"}, {"embedding", {0.3, 0.2}}}};
  r = client().Post("/v1/assess/batch", body, token("robot"));
  EXPECT_EQ(r.status, 403) << r.body;
  EXPECT_EQ(r.json()["field"], "frames[1].robot");
  prompts = client().Get("/v1/prompts?robot=r1", token("expert"));
  EXPECT_TRUE(prompts.json()["prompts"].empty()) << prompts.body;
}

TEST_F(ServerTest, RobotTokenAssessesOnlyAsItself) {
  HttpResult r =
      client().Post("/v1/assess", {{"robot", "r2"}, {"embedding", {0.2, 0.2}}}, token("robot"));
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(r.json()["field"], "robot");
}

TEST_F(ServerTest, TimelineRecordsAssessmentsAndAnswers) {
  const int64_t prompt = AssessAt(0.2f, 0.2f).json()["prompt"]["id"];
  client().Post("/v1/prompts/" + std::to_string(prompt) + "/answer", {{"competent", true}},
                token("expert"));
  AssessAt(0.25f, 0.2f);
  HttpResult t = client().Get("/v1/robots/r1/timeline", token("auditor"));
  ASSERT_EQ(t.status, 200) << t.body;
  nlohmann::json points = t.json()["points"];
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0]["kind"], "assessment");
  EXPECT_TRUE(points[0]["asked"].get<bool>());
  EXPECT_EQ(points[1]["kind"], "answer");
  EXPECT_EQ(points[1]["answer"], true);
  EXPECT_EQ(points[2]["verdict"], "competent");
  EXPECT_EQ(client().Get("/v1/robots/nobody/timeline", token("auditor")).status, 404);
}

}  // namespace
}  // namespace kenning::testing
