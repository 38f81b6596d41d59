// POST /v1/prompts/{id}/answer through the real server: an answer is one
// transaction (a disk fault anywhere in it leaves all of it or none, and the
// retry succeeds), and with two prompts open in one session each answer
// labels its own prompt's frames.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <thread>

#include "ontology/sqlite_store.h"
#include "tests/ontology/raw_db.h"
#include "tests/server/failing_vfs.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

std::string AnswerPath(int64_t id) { return "/v1/prompts/" + std::to_string(id) + "/answer"; }

// In the toy world (tests/server/server_fixture.h) with the default method a
// frame joins an open prompt in the same reference environment (their
// environment overlap is ~1) and not one in another (~0); S* is 0.5/sqrt(ln 2)
// in the plane's units, so without a previous endpoint an answer labels the
// frames within 0.5 of its own.
class PromptAnswerTest : public ServerTest {
 protected:
  //! The prompt (x, y) raised or joined, checking which.
  int64_t At(float x, float y, bool created) {
    HttpResult r = AssessAt(x, y);
    EXPECT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json()["prompt"]["created"], created) << r.body;
    return r.json()["prompt"]["id"].is_number() ? r.json()["prompt"]["id"].get<int64_t>() : -1;
  }
  HttpResult Answer(int64_t prompt, bool competent) {
    return client().Post(AnswerPath(prompt), {{"competent", competent}}, token("expert"));
  }
  //! Experiences of `prompt` with `source` as "x,y:label" strings, by id.
  std::vector<std::string> Experiences(int64_t prompt, ontology::ExperienceSource source) {
    std::vector<std::string> out;
    auto memory = store_->ListExperiences("default");
    EXPECT_TRUE(memory.ok());
    for (const auto& e : *memory) {
      if (e.prompt_id != prompt || e.source != source) continue;
      char text[64];
      std::snprintf(text, sizeof(text), "%g,%g:%s", e.embedding[0], e.embedding[1],
                    e.competent ? "competent" : "not");
      out.push_back(text);
    }
    return out;
  }
  std::vector<std::string> Propagated(int64_t prompt) {
    return Experiences(prompt, ontology::ExperienceSource::kPropagated);
  }
  std::string Count(const std::string& sql) {
    ontology::RawDb raw(dir_ / "data" / "kenning.db");
    return raw.Text(sql);
  }
  int AnswerRows(int64_t prompt) {
    int n = 0;
    EXPECT_TRUE(store_
                    ->QueryAudit({.action = "prompt.answer", .entity_id = std::to_string(prompt)},
                                 [&](const ontology::AuditRecord&) { return ++n, true; })
                    .ok());
    return n;
  }

  //! Office prompt a and forest prompt b open in one session, a frame joining
  //! each; answered a (competent) then b (not), or b first.
  void TwoOpenPrompts(bool a_first) {
    const int64_t a = At(0.2f, 0.2f, true);
    const int64_t b = At(6.2f, 0.2f, true);
    EXPECT_EQ(At(0.3f, 0.25f, false), a);  // 0.11 from a
    EXPECT_EQ(At(6.3f, 0.25f, false), b);  // 0.11 from b
    // The first answer has no previous endpoint: its frame is within 0.5.
    // The second has the first: its frame is 0.11 from its own prompt and
    // about 6 from the other.
    for (const auto& [prompt, competent] :
         a_first ? std::vector<std::pair<int64_t, bool>>{{a, true}, {b, false}}
                 : std::vector<std::pair<int64_t, bool>>{{b, false}, {a, true}}) {
      HttpResult r = Answer(prompt, competent);
      ASSERT_EQ(r.status, 200) << r.body;
      EXPECT_EQ(r.json()["propagated"], 1) << "prompt " << prompt << ": " << r.body;
    }
    EXPECT_EQ(Propagated(a), (std::vector<std::string>{"0.3,0.25:competent"}));
    EXPECT_EQ(Propagated(b), (std::vector<std::string>{"6.3,0.25:not"}));
    EXPECT_EQ(Count("SELECT count(*) FROM observations"), "0");
    // The memory is live: both frames are known now.
    EXPECT_EQ(AssessAt(0.3f, 0.25f).json()["action"], "continue");
    EXPECT_EQ(AssessAt(6.3f, 0.25f).json()["action"], "request_assistance");
  }
};

TEST_F(PromptAnswerTest, TwoOpenPromptsInOneSessionAnsweredInOrder) { TwoOpenPrompts(true); }

TEST_F(PromptAnswerTest, TwoOpenPromptsInOneSessionAnsweredInReverse) { TwoOpenPrompts(false); }

// The disk fails after 0, 1, 2, ... successful writes of the answer, i.e. at
// every page of its transaction, its commit and its sync, until one attempt
// gets through: after every refused attempt the store holds none of the
// answer (or, when only the sync was refused and SQLite kept the committed
// frames, all of it), and the attempt after it answers the prompt whole.
// A frame that joins a prompt is answered before its observation is
// written (queued, the default); an answer sent right after ten of them
// still takes every one (its audit row counts what it took), since it
// commits after them.
TEST_F(PromptAnswerTest, AnAnswerRightAfterQueuedFramesTakesEveryOne) {
  const int64_t p = At(0.2f, 0.2f, true);
  for (int i = 1; i <= 10; ++i) EXPECT_EQ(At(0.2f + 0.01f * float(i), 0.2f, false), p);
  HttpResult r = Answer(p, true);
  ASSERT_EQ(r.status, 200) << r.body;
  std::vector<ontology::AuditRecord> rows = AuditRows("prompt.answer");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(nlohmann::json::parse(rows[0].details_json)["observations"], 10)
      << rows[0].details_json;
}

// Answered through another store on the same database (another replica)
// that this server has not heard of: a frame asked to be written finds out
// at once and raises a prompt of its own, as before; a queued one (the
// default) is told it joined, and its observation, refused by the store, is
// counted and not learned from.
TEST_F(PromptAnswerTest, AFrameJoiningAPromptAnsweredElsewhere) {
  const int64_t p = At(0.2f, 0.2f, true);
  {
    auto other = ontology::SqliteStore::OpenExistingDataDir(dir_ / "data");
    ASSERT_TRUE(other.ok()) << other.status().ToString();
    ASSERT_TRUE((*other)->AnswerPrompt(p, {true, ""}, ontology::Actor{"bob", "expert"}).ok());
  }
  EXPECT_EQ(At(0.21f, 0.2f, false), p);  // as far as this server knows, p is open
  auto not_written = [&] {
    return MetricValue(client().Get("/metrics", token("auditor")).body,
                       "kenning_observations_not_written_total");
  };
  for (int i = 0; i < 100 && not_written() < 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(not_written(), 1);

  HttpResult w = client().Post(
      "/v1/assess?audit=written",
      {{"robot", "r1"}, {"session", "drive-1"}, {"embedding", {0.22f, 0.2f}}}, token("robot"));
  ASSERT_EQ(w.status, 200) << w.body;
  EXPECT_EQ(w.json()["prompt"]["created"], true) << w.body;
  EXPECT_NE(w.json()["prompt"]["id"], p) << w.body;
  EXPECT_EQ(Count("SELECT count(*) FROM observations WHERE prompt_id = " + std::to_string(p)), "0");
  EXPECT_EQ(not_written(), 1);
}

TEST_F(PromptAnswerTest, AFaultAnywhereInAnAnswerLeavesAllOrNothing) {
  StopServer();
  store_.reset();
  ontology::SqliteStoreOptions options;
  options.vfs = FailingVfs::Name();
  auto store = ontology::SqliteStore::OpenDataDir(dir_ / "data", options);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  store_ = *std::move(store);
  StartServer();

  const int64_t a = At(0.2f, 0.2f, true);
  EXPECT_EQ(At(0.3f, 0.25f, false), a);
  const std::string waiting =
      "SELECT count(*) FROM observations WHERE prompt_id = " + std::to_string(a);
  int frames = 1, refused = 0;
  bool whole = false;
  long last = 0;
  for (int ok_writes = 0; !whole; ++ok_writes) {
    ASSERT_LT(ok_writes, 200) << "the answer never got through";
    SCOPED_TRACE("fault after " + std::to_string(ok_writes) + " writes");
    ASSERT_TRUE(api_->state().audit->Flush().ok());  // no other writer meanwhile
    FailingVfs::FailAfter(ok_writes, SQLITE_IOERR);
    HttpResult r = Answer(a, true);
    FailingVfs::Heal();
    last = r.status;
    whole = store_->GetPrompt(a)->status == ontology::PromptStatus::kAnswered;
    if (r.status == 200) {
      ASSERT_TRUE(whole);
      EXPECT_EQ(r.json()["propagated"], frames) << r.body;
    } else {
      ++refused;
      EXPECT_EQ(r.status, 503) << r.body;
      EXPECT_EQ(r.json()["type"], "/problems/unavailable") << r.body;
    }
    if (!whole) {
      EXPECT_TRUE(Experiences(a, ontology::ExperienceSource::kHuman).empty());
      EXPECT_TRUE(Propagated(a).empty());
      EXPECT_EQ(Count(waiting), std::to_string(frames));
      EXPECT_EQ(AnswerRows(a), 0);
      if (refused == 1) {
        // The prompt is still open: a frame near it still joins it (0.1 from
        // the prompt's frame, more than the merge distance 0.06: it is kept).
        EXPECT_EQ(At(0.2f, 0.3f, false), a);
        ++frames;
      }
      continue;
    }
    EXPECT_EQ(Experiences(a, ontology::ExperienceSource::kHuman).size(), 1u);
    std::vector<std::string> expected = {"0.3,0.25:competent"};
    if (frames == 2) expected.push_back("0.2,0.3:competent");
    EXPECT_EQ(Propagated(a), expected);
    EXPECT_EQ(Count(waiting), "0");
    EXPECT_EQ(AnswerRows(a), 1);
    if (r.status != 200) {
      EXPECT_EQ(Answer(a, true).status, 409);
    }
  }
  EXPECT_GT(refused, 2);  // the fault landed at several points
  HttpResult verify = client().Get("/v1/audit/verify", token("auditor"));
  ASSERT_EQ(verify.status, 200) << verify.body;
  EXPECT_TRUE(verify.json()["ok"].get<bool>()) << verify.body;
  // The service learned the answer it acknowledged; one that SQLite kept
  // after refusing its sync is learned at the next start.
  if (last != 200) StartServer();
  EXPECT_EQ(AssessAt(0.3f, 0.25f).json()["action"], "continue");
}

}  // namespace
}  // namespace kenning::testing
