// What an assessment's response says of its audit row, through the real
// server: "written" (asked for with ?audit=written) means the row is in the
// store, with the response's time, by the time the response arrives (the
// batcher's group commit, server/audit_batcher.h); "queued", the default,
// says it is not yet.
#include <gtest/gtest.h>

#include <map>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

// Every "assess" row in the store: assessment id -> row time.
std::map<std::string, std::string> AssessRows(ontology::Store& store) {
  std::map<std::string, std::string> rows;
  EXPECT_TRUE(store
                  .QueryAudit({.action = "assess"},
                              [&](const ontology::AuditRecord& r) {
                                rows[json::parse(r.details_json)["outputs"]["assessment"]] = r.time;
                                return true;
                              })
                  .ok());
  return rows;
}

// The batcher's timed write comes 200 ms after a row; each response below is
// read from the store at once, so each row was written before its response.
TEST_F(ServerTest, AnAssessmentAskedToBeWrittenIsAnsweredOnlyOnceItsRowIsStored) {
  for (int i = 0; i < 5; ++i) {
    HttpResult r = client().Post(
        "/v1/assess?audit=written",
        {{"robot", "r1"}, {"embedding", {0.2f + 0.01f * static_cast<float>(i), 0.2f}}},
        token("robot"));
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json()["audit"], "written");
    const std::map<std::string, std::string> rows = AssessRows(*store_);
    const std::string id = r.json()["id"];
    ASSERT_TRUE(rows.contains(id)) << "assessment " << i << " " << id << " answered unrecorded";
    EXPECT_EQ(rows.at(id), r.json()["time"]) << "the row carries the assessment's time";
  }
  json body = {{"robot", "r1"},
               {"session", "s"},
               {"frames", {{{"embedding", {6.2, 0.2}}}, {{"embedding", {6.3, 0.2}}}}}};
  HttpResult batch = client().Post("/v1/assess/batch?audit=written", body, token("robot"));
  ASSERT_EQ(batch.status, 200) << batch.body;
  const std::map<std::string, std::string> rows = AssessRows(*store_);
  const json answer = batch.json();  // the loop below reads into it
  ASSERT_EQ(answer["assessments"].size(), 2u);
  for (const json& a : answer["assessments"]) {
    EXPECT_TRUE(rows.contains(a["id"].get<std::string>())) << a["id"];
    EXPECT_EQ(a["audit"], "written");
  }
  EXPECT_EQ(rows.size(), 7u);
}

TEST_F(ServerTest, AnAssessmentSaysItsAuditRowIsQueuedUnlessAskedToWait) {
  HttpResult r = AssessAt(0.2f, 0.2f);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["audit"], "queued");
  HttpResult bad = client().Post("/v1/assess?audit=later", {{"robot", "r1"}, {"embedding", {1, 1}}},
                                 token("robot"));
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_EQ(bad.json()["type"], "/problems/invalid-input");
  EXPECT_NE(bad.json()["detail"].get<std::string>().find("'written'"), std::string::npos);
  // The refused request assessed nothing: one row, the first assessment's.
  ASSERT_TRUE(api_->state().audit->Flush().ok());
  EXPECT_EQ(AssessRows(*store_).size(), 1u);
}

}  // namespace
}  // namespace kenning::testing
