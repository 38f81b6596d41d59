// A robot that waits for an answer keeps sending near-identical frames; the
// answer stores those that carry information (MethodConfig::merge_fraction),
// through the real server in the toy world (tests/server/server_fixture.h).
// Its kernel width: S* 0.117 × scale 5.13 = 0.60 in the plane's units, so
// frames nearer than 0.06 to one kept from the same answer are merged.
#include <gtest/gtest.h>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

double MemoryRows(HttpClient& client, const std::string& token) {
  const std::string text = client.Get("/metrics", token).body;
  const std::string name = "kenning_memory_rows{skill=\"default\"} ";
  const size_t at = text.find(name);
  return at == std::string::npos ? -1 : std::stod(text.substr(at + name.size()));
}

TEST_F(ServerTest, AWaitingRobotsNearIdenticalFramesAddOneRowAndDistinctOnesTheirOwn) {
  // The calibration the figures above assume.
  const json info = client().Get("/v1/info", token("auditor")).json();
  const double width = info["calibration"]["kernel_width"].get<double>() *
                       info["calibration"]["scale"].get<double>();
  ASSERT_NEAR(width, 0.60, 0.01);

  const json first = AssessAt(0.2f, 6.2f, "wait").json();
  ASSERT_EQ(first["action"], "ask_human");
  const int64_t prompt = first["prompt"]["id"];
  // 50 frames within 0.025 of the first: the robot standing still.
  for (int i = 1; i <= 50; ++i) {
    const json j = AssessAt(0.2f + 0.0005f * static_cast<float>(i), 6.2f, "wait").json();
    ASSERT_EQ(j["prompt"]["id"], prompt) << j.dump();
  }
  // Then it moves: 0.2 from the first (kept), 0.03 past that (merged with
  // it), 0.3 from the first and 0.1 from the kept one (kept).
  for (float y : {6.4f, 6.43f, 6.5f}) {
    ASSERT_EQ(AssessAt(0.2f, y, "wait").json()["prompt"]["id"], prompt);
  }
  HttpResult answer = client().Post("/v1/prompts/" + std::to_string(prompt) + "/answer",
                                    {{"competent", false}}, token("expert"));
  ASSERT_EQ(answer.status, 200) << answer.body;
  EXPECT_EQ(answer.json()["propagated"], 2);
  EXPECT_EQ(MemoryRows(client(), token("auditor")), 3);  // the answered frame and two
  // Every frame of the wait is known from what was kept.
  for (float y : {6.2f, 6.43f, 6.5f}) {
    const json j = AssessAt(0.21f, y, "after").json();
    EXPECT_EQ(j["action"], "request_assistance") << y << ": " << j.dump();
  }
  // A retraction takes back exactly those three rows.
  HttpResult taken = client().Post("/v1/prompts/" + std::to_string(prompt) + "/retract",
                                   json::object(), token("expert"));
  ASSERT_EQ(taken.status, 200) << taken.body;
  EXPECT_EQ(taken.json()["retracted"], 3);
  EXPECT_EQ(MemoryRows(client(), token("auditor")), 0);
}

}  // namespace
}  // namespace kenning::testing
