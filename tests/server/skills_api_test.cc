// One rule for skill names through real HTTP: case-insensitive, stored
// folded, the same skill whichever entry point names it; a frame for a skill
// nobody created is refused with 404 naming the request that creates it.
#include <gtest/gtest.h>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

class SkillsApiTest : public ServerTest {
 protected:
  HttpResult Assess(const json& frame) {
    return client().Post("/v1/assess", frame, token("robot"));
  }
  json Frame(float x, float y, const std::string& skill) {
    json f = {{"robot", "r1"}, {"session", "s"}, {"embedding", {x, y}}};
    if (!skill.empty()) f["skill"] = skill;
    return f;
  }
  int64_t Prompts(const std::string& query = "") {
    HttpResult r = client().Get("/v1/prompts" + query, token("expert"));
    EXPECT_EQ(r.status, 200) << r.body;
    return static_cast<int64_t>(r.json()["prompts"].size());
  }
  json SkillNames() {
    HttpResult r = client().Get("/v1/skills", token("expert"));
    EXPECT_EQ(r.status, 200) << r.body;
    const json body = r.json();
    json names = json::array();
    for (const json& s : body["skills"]) names.push_back(s["name"]);
    return names;
  }
};

TEST_F(SkillsApiTest, ASkillWithCapitalLettersLearnsFromItsAnswers) {
  HttpResult created = client().Post("/v1/skills", {{"name", "CaseTest"}}, token("expert"));
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(created.json()["name"], "casetest");
  EXPECT_EQ(SkillNames(), json({"default", "casetest"}));

  json first = Assess(Frame(0.2f, 0.2f, "CaseTest")).json();
  EXPECT_EQ(first["skill"], "casetest");
  EXPECT_EQ(first["competence"]["verdict"], "unknown");
  ASSERT_TRUE(first.contains("prompt")) << first.dump();
  const std::string answer = "/v1/prompts/" + std::to_string(first["prompt"]["id"].get<int>());
  EXPECT_EQ(Prompts("?skill=CASETEST"), 1);  // the prompts filter folds too
  ASSERT_EQ(client().Post(answer + "/answer", {{"competent", true}}, token("expert")).status, 200);

  // The identical frame is now in the memory at distance 0: P(known) is past
  // the default's continue threshold, 1 − 0.1 / 20 = 0.995.
  for (const std::string spelling : {"CaseTest", "casetest", "  CASETEST "}) {
    json again = Assess(Frame(0.2f, 0.2f, spelling)).json();
    EXPECT_EQ(again["skill"], "casetest") << spelling;
    EXPECT_GE(again["known"]["p"].get<double>(), 0.995) << spelling;
    EXPECT_EQ(again["competence"]["verdict"], "competent") << spelling;
    EXPECT_FALSE(again.contains("prompt")) << spelling;
  }
  // The default skill learned nothing from it.
  EXPECT_EQ(Assess(Frame(0.2f, 0.2f, "")).json()["competence"]["verdict"], "unknown");
}

TEST_F(SkillsApiTest, CreatingASkillAgainInAnyCaseAnswersTheSameSkill) {
  HttpResult created = client().Post("/v1/skills", {{"name", "Person Detection"}}, token("expert"));
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(created.json()["name"], "person detection");
  for (const std::string spelling :
       {"person detection", "PERSON   DETECTION", " Person Detection"}) {
    HttpResult again = client().Post("/v1/skills", {{"name", spelling}}, token("expert"));
    EXPECT_EQ(again.status, 200) << spelling << ": " << again.body;
    EXPECT_EQ(again.json()["id"], created.json()["id"]) << spelling;
  }
  EXPECT_EQ(SkillNames(), json({"default", "person detection"}));
  HttpResult too_long =
      client().Post("/v1/skills", {{"name", std::string(129, 'a')}}, token("expert"));
  EXPECT_EQ(too_long.status, 400);
  EXPECT_EQ(too_long.json()["field"], "name");
}

TEST_F(SkillsApiTest, ASkillNobodyCreatedIsRefusedWithTheRequestThatCreatesIt) {
  const int64_t before = Prompts();
  HttpResult r = Assess(Frame(0.2f, 0.2f, "never-created"));
  EXPECT_EQ(r.status, 404) << r.body;
  EXPECT_EQ(r.json()["type"], "/problems/not-found");
  EXPECT_EQ(r.json()["field"], "skill");
  const std::string detail = r.json()["detail"];
  EXPECT_NE(detail.find("never-created"), std::string::npos) << detail;
  EXPECT_NE(detail.find("POST /v1/skills"), std::string::npos) << detail;
  // A batch with one such frame assesses none of them.
  HttpResult batch = client().Post(
      "/v1/assess/batch",
      {{"robot", "r1"},
       {"frames", {{{"embedding", {0.2, 0.2}}}, {{"embedding", {0.3, 0.2}}, {"skill", "Nope"}}}}},
      token("robot"));
  EXPECT_EQ(batch.status, 404) << batch.body;
  EXPECT_EQ(batch.json()["field"], "frames[1].skill");
  // Query parameters (a raw image body) follow the same rule.
  HttpResult raw =
      client().Request("POST", "/v1/assess?robot=r1&skill=Nope", "not an image",
                       {"Content-Type: image/png", "Authorization: Bearer " + token("robot")});
  EXPECT_EQ(raw.status, 404) << raw.body;
  EXPECT_EQ(Prompts(), before);
  EXPECT_EQ(SkillNames(), json({"default"}));
}

TEST_F(SkillsApiTest, TheDefaultSkillNeedsNoNameOnAFreshStore) {
  for (const std::string spelling : {"", "default", "Default", " DEFAULT "}) {
    HttpResult r = Assess(Frame(0.2f, 0.2f, spelling));
    EXPECT_EQ(r.status, 200) << spelling << ": " << r.body;
    EXPECT_EQ(r.json()["skill"], "default") << spelling;
  }
}

TEST_F(SkillsApiTest, AStatementNamingASkillCreatesItFolded) {
  HttpResult s = client().Post(
      "/v1/statements",
      {{"polarity", "not_competent"}, {"concept", "nature"}, {"skill", "Person Detection"}},
      token("expert"));
  ASSERT_EQ(s.status, 201) << s.body;
  EXPECT_EQ(s.json()["skill"], "person detection");
  EXPECT_EQ(SkillNames(), json({"default", "person detection"}));
  HttpResult listed = client().Get("/v1/statements?skill=PERSON%20DETECTION", token("expert"));
  ASSERT_EQ(listed.status, 200) << listed.body;
  EXPECT_EQ(listed.json()["statements"].size(), 1u);
  HttpResult r = Assess(Frame(6.2f, 0.2f, "PERSON DETECTION"));
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["skill"], "person detection");
  EXPECT_TRUE(r.json()["expert"]["explanation"].is_object()) << r.body;
}

}  // namespace
}  // namespace kenning::testing
