// A skill's own settings and prompt timeouts, through the real server in the
// toy world (tests/server/server_fixture.h). In the toy world the kernel
// width is S* ≈ 0.60 raw units (0.117 × scale 5.13), so a frame at distance
// d from a memory has P(known) = exp(−d²/S*²): 1 at d = 0, ≈ 0.78 at
// d = 0.3. A competent verdict needs P(known) ≥ 1 − (1 − 0.5)/w for the
// continue weight w: 0.5 at w = 1, 0.975 at w = 20 (docs/methods.md).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

class SkillSettingsTest : public ServerTest {
 protected:
  HttpResult Patch(const json& body, const std::string& role = "admin",
                   const std::string& skill = "default") {
    std::vector<std::string> headers = HttpClient::Auth(token(role));
    headers.push_back("Content-Type: application/json");
    return client().Request("PATCH", "/v1/skills/" + skill + "/settings", body.dump(), headers);
  }
  json Skill(const std::string& skill = "default") {
    HttpResult r = client().Get("/v1/skills/" + skill, token("expert"));
    EXPECT_EQ(r.status, 200) << r.body;
    return r.json();
  }
  int64_t Answer(int64_t prompt, bool competent) {
    HttpResult r = client().Post("/v1/prompts/" + std::to_string(prompt) + "/answer",
                                 {{"competent", competent}}, token("expert"));
    EXPECT_EQ(r.status, 200) << r.body;
    return prompt;
  }
  // Raises a prompt at (x, y) and answers it.
  void Teach(float x, float y, bool competent) {
    const json first = AssessAt(x, y).json();
    ASSERT_EQ(first["action"], "ask_human") << first.dump();
    Answer(first["prompt"]["id"], competent);
  }
};

// The default as served: CA-zero calibrated, stops at P ≥ 0.9 and goes on at
// P ≥ 1 − (1 − 0.9) / 20 = 0.995; every answer names both.
TEST_F(SkillSettingsTest, TheCalibratedDefaultNamesItsThresholds) {
  const json fresh = Skill();
  EXPECT_EQ(fresh["effective"]["continue_weight"], 20.0);
  EXPECT_EQ(fresh["effective"]["known_threshold"], 0.9);
  const json a = AssessAt(0.2f, 0.2f).json();
  EXPECT_DOUBLE_EQ(a["known"]["threshold"].get<double>(), 0.9) << a.dump();
  EXPECT_NE(a["versions"]["calibration"].get<std::string>().find(
                "known=calibrated stop=0.9 continue=0.995"),
            std::string::npos)
      << a.dump();
  // A skill's known_threshold is the calibrated stop probability.
  ASSERT_EQ(Patch({{"version", 1}, {"known_threshold", 0.8}}).status, 200);
  EXPECT_EQ(Skill()["effective"]["known_threshold"], 0.8);
  const json after = AssessAt(0.2f, 0.2f).json();
  EXPECT_DOUBLE_EQ(after["known"]["threshold"].get<double>(), 0.8) << after.dump();
  EXPECT_NE(after["versions"]["settings"].get<std::string>().find("known_threshold=0.8 "),
            std::string::npos)
      << after.dump();
}

// The rule without the calibration, whose P(known) is the kernel read off
// the toy world.
TEST_F(SkillSettingsTest, AnAdminRaisesTheContinueWeightAndTheNextFrameIsAskedAbout) {
  method_.known_calibration.enabled = false;
  method_.continue_weight = 1;
  StartServer();
  const json fresh = Skill();
  EXPECT_EQ(fresh["version"], 1);
  EXPECT_TRUE(fresh["settings"]["continue_weight"].is_null());
  EXPECT_EQ(fresh["effective"]["continue_weight"], 1.0);
  EXPECT_EQ(fresh["effective"]["known_threshold"], 0.5);
  EXPECT_EQ(fresh["effective"]["prompt_timeout_s"], 300);
  EXPECT_EQ(fresh["effective"]["fallback"], "request_assistance");

  Teach(0.2f, 0.2f, true);
  const json before = AssessAt(0.2f, 0.5f).json();  // d = 0.3: P ≈ 0.78 ≥ 0.5
  ASSERT_EQ(before["action"], "continue") << before.dump();
  const double p = before["known"]["p"];
  ASSERT_GT(p, 0.5);
  ASSERT_LT(p, 0.975);
  EXPECT_NE(before["versions"]["settings"].get<std::string>().find("v1 "), std::string::npos)
      << before.dump();

  HttpResult changed = Patch({{"version", 1}, {"continue_weight", 20}});
  ASSERT_EQ(changed.status, 200) << changed.body;
  EXPECT_EQ(changed.json()["version"], 2);
  EXPECT_EQ(changed.json()["settings"]["continue_weight"], 20.0);
  EXPECT_EQ(changed.json()["effective"]["continue_weight"], 20.0);

  // The same frame now needs P(known) ≥ 0.975 to go on: it is asked about;
  // the identical frame (P = 1) still goes on.
  const json after = AssessAt(0.2f, 0.5f).json();
  EXPECT_EQ(after["action"], "ask_human") << after.dump();
  EXPECT_DOUBLE_EQ(after["known"]["p"].get<double>(), p);
  const std::string settings = after["versions"]["settings"];
  EXPECT_NE(settings.find("v2 "), std::string::npos) << settings;
  EXPECT_NE(settings.find("continue_weight=20"), std::string::npos) << settings;
  EXPECT_EQ(AssessAt(0.2f, 0.2f).json()["action"], "continue");

  // Audited with before and after.
  ASSERT_TRUE(api_->state().audit->Flush().ok());
  const std::vector<ontology::AuditRecord> rows = AuditRows("skill.settings");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].actor, "root");
  const json d = json::parse(rows[0].details_json);
  EXPECT_TRUE(d["before"]["settings"]["continue_weight"].is_null());
  EXPECT_EQ(d["after"]["settings"]["continue_weight"], 20.0);
  EXPECT_EQ(d["after"]["version"], 2);

  // Settings are stored: after a restart the frame is still asked about.
  StartServer();
  EXPECT_EQ(Skill()["version"], 2);
  EXPECT_EQ(AssessAt(0.2f, 0.5f).json()["action"], "ask_human");

  // null gives the method's value back.
  ASSERT_EQ(Patch({{"version", 2}, {"continue_weight", nullptr}}).status, 200);
  EXPECT_EQ(AssessAt(0.2f, 0.5f).json()["action"], "continue");
}

TEST_F(SkillSettingsTest, BadSettingsAreRefusedAndChangeNothing) {
  HttpResult expert = Patch({{"version", 1}, {"known_threshold", 0.6}}, "expert");
  EXPECT_EQ(expert.status, 403) << expert.body;

  HttpResult range = Patch({{"version", 1}, {"known_threshold", 1.5}});
  EXPECT_EQ(range.status, 400) << range.body;
  EXPECT_NE(range.json()["detail"].get<std::string>().find("known_threshold"), std::string::npos);

  HttpResult weight = Patch({{"version", 1}, {"continue_weight", 0.5}});
  EXPECT_EQ(weight.status, 400) << weight.body;

  HttpResult unknown = Patch({{"version", 1}, {"threshold", 0.6}});
  EXPECT_EQ(unknown.status, 400) << unknown.body;
  EXPECT_NE(unknown.json()["detail"].get<std::string>().find("known_threshold, expert_threshold"),
            std::string::npos)
      << "names the settings that exist: " << unknown.body;

  HttpResult fallback = Patch({{"version", 1}, {"fallback", "ask_human"}});
  EXPECT_EQ(fallback.status, 400) << fallback.body;

  HttpResult missing = Patch({{"known_threshold", 0.6}});
  EXPECT_EQ(missing.status, 428) << missing.body;
  EXPECT_NE(missing.json()["detail"].get<std::string>().find("read the skill for its version"),
            std::string::npos)
      << "says what to read, a skill, not a statement: " << missing.body;

  HttpResult nobody = Patch({{"version", 1}, {"known_threshold", 0.6}}, "admin", "welding");
  EXPECT_EQ(nobody.status, 404) << nobody.body;

  ASSERT_EQ(Patch({{"version", 1}, {"known_threshold", 0.6}}).status, 200);
  HttpResult stale = Patch({{"version", 1}, {"known_threshold", 0.7}});
  EXPECT_EQ(stale.status, 409) << stale.body;
  EXPECT_EQ(stale.json()["current"]["settings"]["known_threshold"], 0.6);

  const json now = Skill();
  EXPECT_EQ(now["version"], 2) << "only the one good change was made";
  EXPECT_EQ(now["settings"]["known_threshold"], 0.6);
}

TEST_F(SkillSettingsTest, APromptNobodyAnswersTimesOutAndTheRobotIsToldTheFallback) {
  ASSERT_EQ(Patch({{"version", 1}, {"prompt_timeout_s", 1}}).status, 200);
  const json first = AssessAt(3.0f, 3.0f).json();
  ASSERT_EQ(first["action"], "ask_human") << first.dump();
  const int64_t prompt = first["prompt"]["id"];
  EXPECT_FALSE(first["prompt"]["timed_out"].get<bool>());

  // The robot waits for the answer; the wait ends at the deadline, 1 s after
  // the prompt was raised, not after the 10 s asked for.
  const auto start = std::chrono::steady_clock::now();
  HttpResult waited =
      client().Get("/v1/prompts/" + std::to_string(prompt) + "?wait=10", token("robot"));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(waited.status, 200) << waited.body;
  const json w = waited.json();
  EXPECT_EQ(w["status"], "pending") << "the prompt can still be answered";
  EXPECT_TRUE(w["timed_out"].get<bool>()) << w.dump();
  EXPECT_EQ(w["fallback"], "request_assistance");
  EXPECT_FALSE(w["deadline"].is_null());
  EXPECT_LT(seconds, 5.0);

  // Frames of the same view join the prompt and are told the fallback.
  const json later = AssessAt(3.0f, 3.05f).json();
  EXPECT_EQ(later["action"], "request_assistance") << later.dump();
  EXPECT_EQ(later["competence"]["source"], "timeout");
  EXPECT_EQ(later["competence"]["verdict"], "unknown");
  EXPECT_EQ(later["prompt"]["id"], prompt);
  EXPECT_TRUE(later["prompt"]["timed_out"].get<bool>());

  // A late answer still teaches the memory.
  Answer(prompt, true);
  EXPECT_EQ(AssessAt(3.0f, 3.0f).json()["action"], "continue");

  // A skill whose fallback is continue: its robot goes on once the prompt
  // times out.
  ASSERT_EQ(Patch({{"version", 2}, {"fallback", "continue"}}).status, 200);
  const json far = AssessAt(-3.0f, 9.0f).json();
  ASSERT_EQ(far["action"], "ask_human") << far.dump();
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const json gone_on = AssessAt(-3.0f, 9.0f).json();
  EXPECT_EQ(gone_on["action"], "continue") << gone_on.dump();
  EXPECT_EQ(gone_on["competence"]["source"], "timeout");

  // 0: prompts never time out.
  ASSERT_EQ(Patch({{"version", 3}, {"prompt_timeout_s", 0}}).status, 200);
  const json never = AssessAt(-3.0f, 9.0f).json();
  EXPECT_EQ(never["action"], "ask_human") << never.dump();
  const json listed = client().Get("/v1/prompts?status=pending", token("expert")).json();
  for (const json& p : listed["prompts"]) {  // the document kept: the loop reads into it
    EXPECT_TRUE(p["deadline"].is_null()) << p.dump();
    EXPECT_FALSE(p["timed_out"].get<bool>()) << p.dump();
  }
}

}  // namespace
}  // namespace kenning::testing
