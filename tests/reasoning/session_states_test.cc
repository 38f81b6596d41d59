#include "reasoning/session_states.h"

#include <gtest/gtest.h>

#include <string>

namespace kenning::reasoning {
namespace {

Endpoint At(float x, bool competent) {
  Endpoint e;
  e.g = search::Vector::Constant(2, x);
  e.competent = competent;
  return e;
}

TEST(SessionStatesTest, KeepsTheEndpointAndTheLastActionApart) {
  SessionStates sessions(4);
  EXPECT_FALSE(sessions.LastEndpoint("a").has_value());
  EXPECT_FALSE(sessions.LastAction("a").has_value());
  sessions.Record("a", Action::kAskHuman, std::nullopt);  // unknown: no endpoint
  EXPECT_EQ(sessions.LastAction("a"), Action::kAskHuman);
  EXPECT_FALSE(sessions.LastEndpoint("a").has_value());
  sessions.SetEndpoint("a", At(1, true));  // an answer
  sessions.Record("a", Action::kRequestAssistance, std::nullopt);
  ASSERT_TRUE(sessions.LastEndpoint("a").has_value()) << "a frame without one keeps the answer's";
  EXPECT_EQ(sessions.LastEndpoint("a")->g[0], 1.0f);
  EXPECT_EQ(sessions.LastAction("a"), Action::kRequestAssistance);
  sessions.Record("a", Action::kContinue, At(2, true));
  EXPECT_EQ(sessions.LastEndpoint("a")->g[0], 2.0f);
  sessions.Forget("a");
  EXPECT_FALSE(sessions.LastAction("a").has_value());
  EXPECT_EQ(sessions.size(), 0u);
}

// Capacity 8: the ninth session drops the least recently updated down to
// 8 − 8/8 = 7, so s0 and s1 go and s2..s8 stay.
TEST(SessionStatesTest, PastItsCapacityTheLeastRecentlyUpdatedGo) {
  SessionStates sessions(8);
  for (int i = 0; i < 8; ++i) sessions.Record("s" + std::to_string(i), Action::kAskHuman, {});
  EXPECT_EQ(sessions.size(), 8u);
  sessions.Record("s8", Action::kContinue, {});
  EXPECT_EQ(sessions.size(), 7u);
  EXPECT_FALSE(sessions.LastAction("s0").has_value());
  EXPECT_FALSE(sessions.LastAction("s1").has_value());
  for (int i = 2; i <= 8; ++i) EXPECT_TRUE(sessions.LastAction("s" + std::to_string(i))) << i;
  // Updating s2 makes it the most recent: the next overflow drops s3 and s4.
  sessions.Record("s2", Action::kContinue, {});
  sessions.Record("s9", Action::kContinue, {});
  EXPECT_EQ(sessions.size(), 8u);
  sessions.Record("s10", Action::kContinue, {});
  EXPECT_EQ(sessions.size(), 7u);
  EXPECT_TRUE(sessions.LastAction("s2").has_value());
  EXPECT_FALSE(sessions.LastAction("s3").has_value());
  EXPECT_FALSE(sessions.LastAction("s4").has_value());
}

}  // namespace
}  // namespace kenning::reasoning
