// Taking a wrong answer back, through the real server in the toy world
// (tests/server/server_fixture.h): the expert answers a kitchen frame
// "competent" by mistake, the robot is told to continue there, the expert
// retracts, and the robot is asked again — and after a restart too.
#include <gtest/gtest.h>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

class RetractTest : public ServerTest {
 protected:
  std::string Path(int64_t prompt, const char* verb) {
    return "/v1/prompts/" + std::to_string(prompt) + "/" + verb;
  }
};

TEST_F(RetractTest, AWrongAnswerTakenBackLeavesTheMemoryAndThePromptIsAskedAgain) {
  const json first = AssessAt(0.2f, 6.2f, "drive").json();
  ASSERT_EQ(first["action"], "ask_human") << first.dump();
  const int64_t prompt = first["prompt"]["id"];
  // Two more frames of the view join the open prompt, 0.1 and 0.2 from the
  // first: farther apart than the merge distance 0.06 (0.1 × S* 0.117 ×
  // scale 5.13 in the toy world), so the answer stores both.
  for (float y : {6.3f, 6.4f}) {
    const json joined = AssessAt(0.2f, y, "drive").json();
    ASSERT_EQ(joined["prompt"]["id"], prompt) << joined.dump();
    EXPECT_FALSE(joined["prompt"]["created"].get<bool>());
  }
  HttpResult wrong = client().Post(Path(prompt, "answer"), {{"competent", true}}, token("expert"));
  ASSERT_EQ(wrong.status, 200) << wrong.body;
  const int64_t propagated = wrong.json()["propagated"];
  ASSERT_EQ(propagated, 2) << "both joined frames lie at the answered view";
  const json mistaken = AssessAt(0.22f, 6.2f, "drive").json();
  ASSERT_EQ(mistaken["action"], "continue") << "the wrong answer is in force: " << mistaken.dump();

  HttpResult taken =
      client().Post(Path(prompt, "retract"), {{"reason", "it was the kitchen"}}, token("expert"));
  ASSERT_EQ(taken.status, 200) << taken.body;
  const json t = taken.json();
  EXPECT_EQ(t["prompt"]["id"], prompt);
  EXPECT_EQ(t["prompt"]["status"], "pending");
  EXPECT_TRUE(t["prompt"]["answer"].is_null());
  // The prompt's own frame and every frame propagated from the answer.
  EXPECT_EQ(t["retracted"], 1 + propagated);
  EXPECT_EQ(t["rejoined"], propagated);

  // The memory is empty again: P(known) is 0 by definition, and the frame
  // joins the prompt that is open again.
  const json again = AssessAt(0.22f, 6.2f, "drive").json();
  EXPECT_EQ(again["known"]["p"], 0.0) << again.dump();
  EXPECT_EQ(again["action"], "ask_human");
  EXPECT_EQ(again["prompt"]["id"], prompt);
  EXPECT_FALSE(again["prompt"]["created"].get<bool>());

  // The audit row says what was taken back, by whom and why.
  ASSERT_TRUE(api_->state().audit->Flush().ok());
  const std::vector<ontology::AuditRecord> rows = AuditRows("prompt.retract");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].actor, "alice");
  EXPECT_EQ(rows[0].entity_id, std::to_string(prompt));
  const json d = json::parse(rows[0].details_json);
  EXPECT_EQ(d["reason"], "it was the kitchen");
  EXPECT_EQ(d["before"]["competent"], true);
  EXPECT_EQ(d["before"]["answered_by"], "alice");
  EXPECT_EQ(d["after"]["status"], "pending");
  EXPECT_EQ(d["retracted"].size(), static_cast<size_t>(1 + propagated));
  // The timeline shows the answer and its retraction.
  const json points = client().Get("/v1/robots/r1/timeline", token("expert")).json()["points"];
  bool retract_point = false;
  for (const json& p : points) {
    retract_point = retract_point ||
                    (p["kind"] == "retract" && p["prompt_id"] == prompt && p["answer"] == true);
  }
  EXPECT_TRUE(retract_point) << points.dump();

  // The right answer now: the frames are known as not competent, also after
  // a restart (the retraction is in the store, not only in the snapshot).
  HttpResult right = client().Post(Path(prompt, "answer"), {{"competent", false}}, token("expert"));
  ASSERT_EQ(right.status, 200) << right.body;
  EXPECT_EQ(AssessAt(0.22f, 6.2f, "drive").json()["action"], "request_assistance");
  StartServer();
  const json restarted = AssessAt(0.22f, 6.2f, "drive").json();
  EXPECT_EQ(restarted["action"], "request_assistance") << restarted.dump();
  EXPECT_EQ(restarted["competence"]["verdict"], "incompetent");
}

TEST_F(RetractTest, OnlyAnAnsweredPromptCanBeRetractedAndOnlyByAnExpert) {
  const int64_t prompt = AssessAt(0.2f, 0.2f).json()["prompt"]["id"];
  HttpResult pending = client().Post(Path(prompt, "retract"), json::object(), token("expert"));
  EXPECT_EQ(pending.status, 409) << pending.body;
  EXPECT_EQ(pending.json()["type"], "/problems/failed-precondition");
  EXPECT_NE(pending.json()["detail"].get<std::string>().find("pending"), std::string::npos);
  EXPECT_EQ(client().Post(Path(999, "retract"), json::object(), token("expert")).status, 404);
  ASSERT_EQ(client().Post(Path(prompt, "answer"), {{"competent", true}}, token("expert")).status,
            200);
  EXPECT_EQ(client().Post(Path(prompt, "retract"), json::object(), token("robot")).status, 403);
  EXPECT_EQ(client().Post(Path(prompt, "retract"), json::object(), token("auditor")).status, 403);
  HttpResult long_reason =
      client().Post(Path(prompt, "retract"), {{"reason", std::string(4001, 'x')}}, token("expert"));
  EXPECT_EQ(long_reason.status, 400);
  EXPECT_EQ(long_reason.json()["field"], "reason");
  // None of the refused requests took anything back.
  EXPECT_EQ(AssessAt(0.22f, 0.2f).json()["action"], "continue");
  EXPECT_EQ(client().Post(Path(prompt, "retract"), json::object(), token("expert")).status, 200);
  EXPECT_EQ(client().Post(Path(prompt, "retract"), json::object(), token("expert")).status, 409);
}

}  // namespace
}  // namespace kenning::testing
