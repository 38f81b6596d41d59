// An auditor rebuilds a verdict from its audit row alone, through the real
// server: each assessment is made with ?audit=written, its row is read back
// with GET /v1/audit, and the rule of docs/api.md ("An assessment's audit
// row") applied to the row's numbers gives the action and verdict the robot
// was told. The rule is written out here from the documentation, not taken
// from reasoning/decision.cc.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <string>
#include <thread>

#include "base/sha256.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

struct Rebuilt {
  std::string zero_verdict;  // CA-zero's alone
  std::string verdict, action, source;
};

// docs/api.md, "An assessment's audit row": the rule, step by step, from
// the row's outputs and versions.
Rebuilt Rebuild(const json& out, const json& versions, const std::string& previous_action = "") {
  const json& k = out["known"];
  const json& x = out["expert"];
  Rebuilt r;
  const double p = k["p"], label = k["label"];
  r.zero_verdict = "unknown";
  if (label < 0 && p >= k["threshold"].get<double>()) r.zero_verdict = "incompetent";
  if (label >= 0 && p >= k["continue_threshold"].get<double>()) r.zero_verdict = "competent";

  bool applies = false, expert_competent = false;
  double expert_p = 0;
  if (!x["explanation"].is_null()) {
    expert_competent = x["explanation"]["competent"];
    expert_p = expert_competent ? x["p_competent"] : x["p_incompetent"];
    applies = expert_p >= x["threshold"].get<double>();
  }
  auto from = [&](bool competent, const char* source) {
    r.verdict = competent ? "competent" : "incompetent";
    r.action = competent ? "continue" : "request_assistance";
    r.source = source;
  };
  if (r.zero_verdict != "unknown") {
    const bool memory_competent = r.zero_verdict == "competent";
    if (applies && expert_competent != memory_competent && expert_p > p) {
      from(expert_competent, "expert");
    } else if (applies && expert_competent != memory_competent && expert_p == p) {
      from(false, "expert");
    } else {
      from(memory_competent, "memory");
    }
  } else if (applies) {
    from(expert_competent, "expert");
  } else if (previous_action == "request_assistance" && label < 0 &&
             p >= k["hold"].get<double>() * k["threshold"].get<double>()) {
    from(false, "memory");  // the stop holds (step 5)
  } else if (previous_action == "request_assistance" && !x["explanation"].is_null() &&
             !expert_competent &&
             x["p_incompetent"].get<double>() >=
                 k["hold"].get<double>() * x["threshold"].get<double>()) {
    from(false, "expert");
  } else if (out["prompt"].is_object() && out["prompt"]["timed_out"].get<bool>()) {
    // The prompt joined timed out: the skill's fallback, named in the
    // versions the row carries.
    const std::string settings = versions["settings"];
    const bool go_on = settings.find("fallback=continue") != std::string::npos;
    r = {r.zero_verdict, "unknown", go_on ? "continue" : "request_assistance", "timeout"};
  } else {
    r = {r.zero_verdict, "unknown", "ask_human", "none"};
  }
  return r;
}

class AssessmentRecordTest : public ServerTest {
 protected:
  // Assesses (x, y) in `session`, waiting for the row; the response.
  json Assess(float x, float y, const std::string& session) {
    HttpResult r = client().Post("/v1/assess?audit=written",
                                 {{"robot", "r1"}, {"session", session}, {"embedding", {x, y}}},
                                 token("robot"));
    EXPECT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json()["audit"], "written");
    responses_.push_back(r.json());
    embeddings_.push_back({x, y});
    return r.json();
  }
  void Answer(const json& assessment, bool competent) {
    ASSERT_TRUE(assessment.contains("prompt")) << assessment.dump();
    const std::string path =
        "/v1/prompts/" + std::to_string(assessment["prompt"]["id"].get<int64_t>()) + "/answer";
    ASSERT_EQ(client().Post(path, {{"competent", competent}}, token("expert")).status, 200);
  }
  // Every "assess" row as the auditor reads it: assessment id -> details.
  std::map<std::string, json> Rows() {
    HttpResult r = client().Get("/v1/audit?action=assess&limit=1000", token("auditor"));
    EXPECT_EQ(r.status, 200) << r.body;
    std::map<std::string, json> rows;
    const json page = r.json();  // kept: the loop reads into it
    for (const json& row : page["rows"]) {
      EXPECT_EQ(row["entity"], "robot");
      EXPECT_EQ(row["entity_id"], "r1");
      EXPECT_EQ(row["actor"], "r1");
      rows[row["details"]["outputs"]["assessment"].get<std::string>()] = row["details"];
    }
    return rows;
  }

  std::vector<json> responses_;
  std::vector<std::array<float, 2>> embeddings_;
};

TEST_F(AssessmentRecordTest, EveryVerdictIsRebuiltFromItsAuditRowAlone) {
  // Empty memory: ask. Office answered competent, kitchen not competent.
  Answer(Assess(0.2f, 0.2f, "office"), true);
  Answer(Assess(0.2f, 6.2f, "kitchen"), false);
  const json office = Assess(0.25f, 0.2f, "office");    // memory: continue
  const json kitchen = Assess(0.25f, 6.2f, "kitchen");  // memory: request_assistance
  const json forest = Assess(6.2f, 0.2f, "forest");     // nobody knows: ask
  // "not competent in nature": the forest now goes to assistance by the
  // statement; the office stays the memory's (the statement does not apply).
  ASSERT_TRUE(store_
                  ->CreateStatement({ontology::Polarity::kNotCompetent, "nature", "", {}, "", ""},
                                    {"alice", "expert"})
                  .ok());
  ASSERT_TRUE(service_->ReloadKnowledge().ok());
  const json forest_expert = Assess(6.2f, 0.25f, "forest");
  const json office_expert = Assess(0.2f, 0.25f, "office");
  EXPECT_EQ(office["action"], "continue");
  EXPECT_EQ(kitchen["action"], "request_assistance");
  EXPECT_EQ(forest["action"], "ask_human");
  EXPECT_EQ(forest_expert["action"], "request_assistance");
  EXPECT_EQ(forest_expert["competence"]["source"], "expert");
  EXPECT_EQ(office_expert["action"], "continue");

  const std::map<std::string, json> rows = Rows();
  ASSERT_EQ(rows.size(), responses_.size());
  for (size_t i = 0; i < responses_.size(); ++i) {
    const json& a = responses_[i];
    SCOPED_TRACE(a.dump());
    const std::string id = a["id"];
    ASSERT_TRUE(rows.contains(id)) << "no audit row";
    const json& row = rows.at(id);
    // Inputs: who, where, and the frame's digest (SHA-256 of the two floats).
    EXPECT_EQ(row["inputs"]["robot"], "r1");
    EXPECT_EQ(row["inputs"]["skill"], "default");
    EXPECT_EQ(row["inputs"]["session"], a["session"]);
    EXPECT_EQ(row["inputs"]["embedding"]["dims"], 2);
    const std::string floats(reinterpret_cast<const char*>(embeddings_[i].data()),
                             sizeof(float) * 2);
    EXPECT_EQ(row["inputs"]["embedding"]["sha256"], Sha256Hex(floats));
    // The row's figures are the response's.
    const json& out = row["outputs"];
    EXPECT_EQ(out["known"]["p"], a["known"]["p"]);
    EXPECT_EQ(out["known"]["threshold"], a["known"]["threshold"]);
    EXPECT_EQ(out["expert"]["p_incompetent"], a["expert"]["p_incompetent"]);
    EXPECT_EQ(out["competence"], a["competence"]["p"]);
    EXPECT_EQ(row["method"], "default");
    EXPECT_EQ(row["versions"], a["versions"]);
    EXPECT_EQ(out["prompt"].is_null(), !a.contains("prompt"));
    if (!a["known"]["nearest"].is_null()) {
      EXPECT_EQ(out["known"]["nearest"]["id"], a["known"]["nearest"]["id"]);
      EXPECT_EQ(out["known"]["nearest"]["label"], a["known"]["nearest"]["label"]);
    }
    // And the rule applied to them alone gives what the robot was told.
    // The session's previous row (step 5 of the rule).
    std::string previous;
    for (size_t j = 0; j < i; ++j) {
      if (responses_[j]["session"] == a["session"]) previous = responses_[j]["action"];
    }
    const Rebuilt r = Rebuild(out, row["versions"], previous);
    EXPECT_EQ(out["held"].get<bool>(), a["competence"]["held"].get<bool>());
    EXPECT_EQ(r.zero_verdict, out["known"]["verdict"]);
    EXPECT_EQ(r.action, a["action"]);
    EXPECT_EQ(r.verdict, a["competence"]["verdict"]);
    EXPECT_EQ(r.source, a["competence"]["source"]);
    EXPECT_EQ(out["action"], a["action"]);
  }
  // The statement is named in the row that it decided.
  const json& fired =
      rows.at(forest_expert["id"].get<std::string>())["outputs"]["expert"]["explanation"];
  EXPECT_EQ(fired["statement"], forest_expert["expert"]["explanation"]["statement"]);
  EXPECT_EQ(fired["environment"], "forest");
  EXPECT_FALSE(fired["competent"].get<bool>());
}

// The memory knows the forest as competent and the statement says otherwise:
// the larger probability decides, and the row holds both.
TEST_F(AssessmentRecordTest, AConflictBetweenMemoryAndStatementIsRebuiltToo) {
  Answer(Assess(6.2f, 0.2f, "forest"), true);
  ASSERT_TRUE(store_
                  ->CreateStatement({ontology::Polarity::kNotCompetent, "nature", "", {}, "", ""},
                                    {"alice", "expert"})
                  .ok());
  ASSERT_TRUE(service_->ReloadKnowledge().ok());
  const json near = Assess(6.2f, 0.25f, "forest");
  const json row = Rows().at(near["id"].get<std::string>());
  const json& out = row["outputs"];
  EXPECT_TRUE(out["expert"]["applies"].get<bool>()) << out.dump();
  EXPECT_EQ(out["known"]["verdict"], "competent");
  // P(known) of a frame 0.05 from the answered one is near 1, above the
  // statement's 0.37: the memory decides.
  EXPECT_GT(out["known"]["p"].get<double>(), out["expert"]["p_incompetent"].get<double>());
  const Rebuilt r = Rebuild(out, row["versions"]);
  EXPECT_EQ(r.action, "continue");
  EXPECT_EQ(r.action, near["action"]);
  EXPECT_EQ(r.source, "memory");
}

// A prompt nobody answered within its skill's timeout (1 s here): the frame
// that joins it is told the fallback, and its row says so.
TEST_F(AssessmentRecordTest, AFallbackAfterATimeoutIsRebuiltToo) {
  ontology::SkillSettings settings;
  settings.prompt_timeout_s = 1;
  ASSERT_TRUE(store_->UpdateSkillSettings("default", 1, settings, {"root", "admin"}).ok());
  ASSERT_TRUE(service_->ReloadKnowledge().ok());
  const json asked = Assess(3.0f, 3.0f, "yard");
  ASSERT_EQ(asked["action"], "ask_human");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const json late = Assess(3.0f, 3.05f, "yard");
  ASSERT_EQ(late["action"], "request_assistance") << late.dump();
  const json row = Rows().at(late["id"].get<std::string>());
  EXPECT_TRUE(row["outputs"]["prompt"]["timed_out"].get<bool>());
  EXPECT_EQ(row["outputs"]["prompt"]["id"], asked["prompt"]["id"]);
  const Rebuilt r = Rebuild(row["outputs"], row["versions"]);
  EXPECT_EQ(r.action, "request_assistance");
  EXPECT_EQ(r.verdict, "unknown");
  EXPECT_EQ(r.source, "timeout");
  EXPECT_EQ(r.source, late["competence"]["source"]);
}

}  // namespace
}  // namespace kenning::testing
