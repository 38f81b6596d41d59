// A stop that holds (MethodConfig::stop_hold, 0.5 in the default method),
// through the real server in the toy world (tests/server/server_fixture.h).
// The documented rule: right after a frame told request_assistance in the
// same session, a frame nobody knows keeps the stop when its deciding memory
// is not competent with P(known) ≥ 0.5 × the known threshold 0.5 = 0.25. The
// toy world's environments are far apart, so the default's environment
// overlap is 1 or 0; the test serves the default with the paper's nearest
// kernel, exp(−d²/S*²), whose P(known) falls smoothly away from a memory.
// The frames' P(known) are read from fresh sessions (where nothing holds),
// and the rule is applied to them here.
#include <gtest/gtest.h>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

TEST_F(ServerTest, AStopHoldsWhileTheEvidenceIsAtLeastHalfTheThreshold) {
  ASSERT_EQ(method_.stop_hold, 0.5);
  method_.known = reasoning::KnownMeasure::kNearestKernel;
  method_.known_calibration.enabled = false;
  StartServer();
  // The kitchen, answered not competent.
  const json first = AssessAt(0.2f, 6.2f, "setup").json();
  ASSERT_EQ(first["action"], "ask_human");
  ASSERT_EQ(
      client()
          .Post("/v1/prompts/" + std::to_string(first["prompt"]["id"].get<int64_t>()) + "/answer",
                {{"competent", false}}, token("expert"))
          .status,
      200);
  // Walking from the kitchen towards the office, fresh sessions: find one
  // frame nobody knows with not-competent evidence in [0.25, 0.5) and one
  // below 0.25.
  std::optional<float> weak, too_weak;
  double weak_p = 0;
  int probe = 0;
  for (float y = 6.2f; y > 4.2f && !(weak && too_weak); y -= 0.05f) {
    const json a = AssessAt(0.2f, y, "probe-" + std::to_string(probe++)).json();
    const double p = a["known"]["p"], competence = a["competence"]["p"];
    if (a["action"] != "ask_human" || competence > 0) continue;  // not competent's evidence only
    if (!weak && p >= 0.25 && p < 0.5) {
      weak = y;
      weak_p = p;
    }
    if (!too_weak && p < 0.25 && p > 0) too_weak = y;
  }
  ASSERT_TRUE(weak.has_value()) << "no frame with evidence in [0.25, 0.5) on the way";
  ASSERT_TRUE(too_weak.has_value()) << "no frame with evidence below 0.25 on the way";

  // In one session: a stop, then the weak frame keeps it.
  const json stop = AssessAt(0.2f, 6.25f, "drive").json();
  ASSERT_EQ(stop["action"], "request_assistance") << stop.dump();
  EXPECT_FALSE(stop["competence"]["held"].get<bool>());
  const json held = AssessAt(0.2f, *weak, "drive").json();
  EXPECT_EQ(held["action"], "request_assistance") << held.dump();
  EXPECT_TRUE(held["competence"]["held"].get<bool>());
  EXPECT_EQ(held["competence"]["source"], "memory");
  EXPECT_EQ(held["competence"]["verdict"], "incompetent");
  EXPECT_DOUBLE_EQ(held["competence"]["p"].get<double>(), -weak_p);
  EXPECT_FALSE(held.contains("prompt")) << "a held stop asks nobody";
  // It holds again from a held stop; evidence below 0.25 is asked about.
  EXPECT_EQ(AssessAt(0.2f, *weak, "drive").json()["action"], "request_assistance");
  const json asked = AssessAt(0.2f, *too_weak, "drive").json();
  EXPECT_EQ(asked["action"], "ask_human") << asked.dump();
  // After an ask, the weak frame is asked about too: nothing to hold.
  EXPECT_EQ(AssessAt(0.2f, *weak, "drive").json()["action"], "ask_human");
}

}  // namespace
}  // namespace kenning::testing
