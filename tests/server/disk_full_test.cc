// A full or failing disk under the real HTTP server: the toy-world store is
// reopened through FailingVfs (tests/server/failing_vfs.h), so every write
// the server makes can be refused the way a full disk refuses it.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <set>

#include "tests/ontology/raw_db.h"
#include "tests/server/failing_vfs.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

std::string PromptAnswerPath(int64_t id) { return "/v1/prompts/" + std::to_string(id) + "/answer"; }

class DiskFullTest : public ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    ReopenStore(FailingVfs::Name());
  }
  void TearDown() override {
    FailingVfs::Heal();
    ServerTest::TearDown();
  }

  //! Stops the server, reopens the store through `vfs` ("": the default)
  //! and serves again.
  void ReopenStore(const std::string& vfs) {
    StopServer();
    store_.reset();
    ontology::SqliteStoreOptions options;
    options.vfs = vfs;
    auto store = ontology::SqliteStore::OpenDataDir(dir_ / "data", options);
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    store_ = *std::move(store);
    StartServer();
  }

  //! A new pending prompt from a frame far from every other one.
  int64_t NewPrompt() {
    HttpResult r = AssessAt(100.0f * static_cast<float>(++far_frames_), -50.0f);
    EXPECT_EQ(r.status, 200) << r.body;
    EXPECT_TRUE(r.json()["prompt"]["created"].get<bool>()) << r.body;
    return r.json()["prompt"]["id"].get<int64_t>();
  }

  void ExpectAuditVerifies() {
    HttpResult verify = client().Get("/v1/audit/verify", token("auditor"));
    ASSERT_EQ(verify.status, 200) << verify.body;
    EXPECT_TRUE(verify.json()["ok"].get<bool>()) << verify.body;
    ontology::RawDb raw(dir_ / "data" / "kenning.db");
    EXPECT_EQ(raw.Text("PRAGMA integrity_check"), "ok");
  }

  //! Every write route refuses with a 503 problem naming the disk while the
  //! fault (`code`) is on; assessing a known place still answers; with the
  //! disk healed the same requests succeed and everything is on disk.
  void WritesAreRefusedThenResume(int code, const std::string& says);

  int far_frames_ = 0;
};

void ExpectDiskProblem(const HttpResult& r, const std::string& says) {
  EXPECT_EQ(r.status, 503) << r.body;
  EXPECT_EQ(r.header("content-type"), "application/problem+json");
  EXPECT_EQ(r.json()["type"], "/problems/unavailable") << r.body;
  const std::string detail = r.json()["detail"];
  EXPECT_NE(detail.find(says), std::string::npos) << detail;
  EXPECT_NE(detail.find("nothing was saved"), std::string::npos) << detail;
}

void DiskFullTest::WritesAreRefusedThenResume(int code, const std::string& says) {
  // Before the fault: one answered prompt makes the office known.
  const int64_t office = AssessAt(0.2f, 0.2f).json()["prompt"]["id"];
  ASSERT_EQ(client().Post(PromptAnswerPath(office), {{"competent", true}}, token("expert")).status,
            200);
  const int64_t pending = NewPrompt();
  HttpResult created =
      client().Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"));
  ASSERT_EQ(created.status, 201) << created.body;
  const std::string statement = "/v1/statements/" + std::to_string(created.json()["id"].get<int>());
  ASSERT_EQ(api_->state().audit->Flush().ok(), true);
  const int assessments_before = 2;

  FailingVfs::FailAfter(0, code);
  const json answer = {{"competent", false}, {"comment", "wet floor"}};
  const json new_statement = {{"text", "competent in lab"}};
  const json edit = {{"text", "not competent in woods"}, {"version", 1}};
  const json new_token = {{"name", "r2"}, {"role", "robot"}};
  ExpectDiskProblem(client().Post(PromptAnswerPath(pending), answer, token("expert")), says);
  ExpectDiskProblem(client().Post("/v1/statements", new_statement, token("expert")), says);
  ExpectDiskProblem(client().Put(statement, edit, token("expert")), says);
  ExpectDiskProblem(client().Post("/v1/tokens", new_token, token("admin")), says);
  EXPECT_GT(FailingVfs::failures(), 0);

  // Assessment needs no write for a known place; its audit row waits, and
  // the response says so. One that asks to be answered once its row is
  // written is refused, and its row is kept for the retry too.
  HttpResult known = AssessAt(0.25f, 0.2f);
  ASSERT_EQ(known.status, 200) << known.body;
  EXPECT_GT(known.json()["known"]["p"].get<double>(), 0.5);
  EXPECT_EQ(known.json()["action"], "continue");
  EXPECT_EQ(known.json()["audit"], "queued");
  HttpResult recorded = client().Post(
      "/v1/assess?audit=written", {{"robot", "r1"}, {"embedding", {0.25f, 0.2f}}}, token("robot"));
  ExpectDiskProblem(recorded, says);
  EXPECT_NE(recorded.json()["detail"].get<std::string>().find("audit row"), std::string::npos);
  EXPECT_EQ(api_->state().audit->pending(), 2u);
  EXPECT_FALSE(api_->state().audit->Flush().ok());
  const std::string metrics = client().Get("/metrics", token("auditor")).body;
  EXPECT_GE(MetricValue(metrics, "kenning_audit_flush_failures_total"), 1) << metrics;
  EXPECT_EQ(MetricValue(metrics, "kenning_audit_rows_written_total"), assessments_before);
  // Reads still answer, with what was stored before the fault.
  EXPECT_EQ(client().Get(statement, token("expert")).json()["version"], 1);
  EXPECT_EQ(client().Get("/v1/statements", token("expert")).json()["statements"].size(), 1u);

  FailingVfs::Heal();
  HttpResult answered = client().Post(PromptAnswerPath(pending), answer, token("expert"));
  EXPECT_EQ(answered.status, 200) << answered.body;
  EXPECT_EQ(client().Post("/v1/statements", new_statement, token("expert")).status, 201);
  HttpResult edited = client().Put(statement, edit, token("expert"));
  EXPECT_EQ(edited.status, 200) << edited.body;
  EXPECT_EQ(edited.json()["version"], 2);
  EXPECT_EQ(client().Post("/v1/tokens", new_token, token("admin")).status, 201);
  ASSERT_TRUE(api_->state().audit->Flush().ok());
  EXPECT_EQ(api_->state().audit->pending(), 0u);
  ExpectAuditVerifies();

  ReopenStore("");
  auto prompt = store_->GetPrompt(pending);
  ASSERT_TRUE(prompt.ok());
  EXPECT_EQ(prompt->status, ontology::PromptStatus::kAnswered);
  auto statements = store_->ListStatements({});
  ASSERT_TRUE(statements.ok());
  EXPECT_EQ(statements->size(), 2u);
  auto tokens = store_->ListTokens();
  ASSERT_TRUE(tokens.ok());
  EXPECT_EQ(tokens->size(), 5u);  // the fixture's four and r2
  // Every assessment has its audit row once: the one refused was retried.
  int assess_rows = 0;
  ASSERT_TRUE(store_
                  ->QueryAudit({.action = "assess"},
                               [&](const ontology::AuditRecord&) { return ++assess_rows, true; })
                  .ok());
  EXPECT_EQ(assess_rows, assessments_before + 2);
  ExpectAuditVerifies();
}

TEST_F(DiskFullTest, FullDiskRefusesWritesWith503ThenResumes) {
  WritesAreRefusedThenResume(SQLITE_FULL, "the disk holding the store is full");
}

TEST_F(DiskFullTest, FailingDiskRefusesWritesWith503ThenResumes) {
  WritesAreRefusedThenResume(SQLITE_IOERR, "the disk holding the store failed to write");
}

// The fault lands after 0, 1, 2, ... 63 successful writes, i.e. at every point
// of a transaction (its pages, the commit frame, the sync). Whatever was
// answered 2xx must be in the store after a reopen; every refusal is a 503.
TEST_F(DiskFullTest, NothingAcknowledgedIsMissingWhereverTheFaultLands) {
  constexpr int kRounds = 64;
  // Pending prompts to answer, one per answering round, created in the store
  // (frames near each other would join one prompt); the restarted service
  // loads them.
  std::vector<int64_t> prompts;
  for (int i = 0; i < kRounds / 4; ++i) {
    ontology::PromptDraft draft;
    draft.robot = "r1";
    draft.session = "drive-1";
    draft.embedding = {static_cast<float>(i), 3.0f};
    draft.embedder = "toy-2d";
    auto p = store_->CreatePrompt(draft, {"r1", "robot"});
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    prompts.push_back(p->id);
  }
  ReopenStore(FailingVfs::Name());
  HttpResult created =
      client().Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"));
  ASSERT_EQ(created.status, 201) << created.body;
  const int64_t edited_id = created.json()["id"];
  const std::string edited = "/v1/statements/" + std::to_string(edited_id);

  std::set<int64_t> acked_statements, acked_prompts;
  std::set<std::string> acked_tokens;
  int64_t version = 1, acked_version = 1, refused = 0, stale = 0;
  for (int round = 0; round < kRounds; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    FailingVfs::FailAfter(round, round % 8 < 4 ? SQLITE_FULL : SQLITE_IOERR);
    HttpResult r;
    switch (round % 4) {
      case 0:
        r = client().Post("/v1/statements", {{"text", "competent in lab"}}, token("expert"));
        if (r.status == 201) acked_statements.insert(r.json()["id"].get<int64_t>());
        break;
      case 1:
        r = client().Put(edited, {{"text", "not competent in woods"}, {"version", version}},
                         token("expert"));
        if (r.status == 200) acked_version = version = r.json()["version"];
        // A commit whose sync was refused can still be in the log (SQLite
        // may keep its frames): then the next edit is stale, and says so.
        if (r.status == 409) version = r.json()["current"]["version"], ++stale;
        break;
      case 2: {
        const std::string name = "robot-" + std::to_string(round);
        r = client().Post("/v1/tokens", {{"name", name}, {"role", "robot"}}, token("admin"));
        if (r.status == 201) acked_tokens.insert(name);
        break;
      }
      case 3:
        r = client().Post(PromptAnswerPath(prompts[round / 4]), {{"competent", true}},
                          token("expert"));
        if (r.status == 200) acked_prompts.insert(prompts[round / 4]);
        break;
    }
    FailingVfs::Heal();
    if (r.status >= 300 && r.status != 409) {
      ++refused;
      EXPECT_EQ(r.status, 503) << r.body;
    }
  }
  // Both outcomes happened: early rounds fail at once, late ones succeed.
  EXPECT_GT(refused, 4);
  EXPECT_GT(acked_statements.size() + acked_tokens.size() + acked_prompts.size(), 4u);
  ExpectAuditVerifies();

  ReopenStore("");
  for (int64_t id : acked_statements) EXPECT_TRUE(store_->GetStatement(id).ok()) << id;
  auto statement = store_->GetStatement(edited_id);
  ASSERT_TRUE(statement.ok());
  EXPECT_GE(statement->version, acked_version);
  EXPECT_EQ(static_cast<int64_t>(store_->StatementHistory(edited_id)->size()), statement->version);
  auto tokens = store_->ListTokens();
  ASSERT_TRUE(tokens.ok());
  std::set<std::string> names;
  for (const ontology::ApiToken& t : *tokens) names.insert(t.name);
  for (const std::string& name : acked_tokens) EXPECT_TRUE(names.contains(name)) << name;
  for (int64_t id : acked_prompts) {
    EXPECT_EQ(store_->GetPrompt(id)->status, ontology::PromptStatus::kAnswered) << id;
  }
  ExpectAuditVerifies();
  std::printf(
      "disk-full rounds: %d, refused %lld (then stale %lld), acknowledged %zu statements, "
      "%zu tokens, %zu answers, statement version %lld\n",
      kRounds, static_cast<long long>(refused), static_cast<long long>(stale),
      acked_statements.size(), acked_tokens.size(), acked_prompts.size(),
      static_cast<long long>(acked_version));
}

}  // namespace
}  // namespace kenning::testing
