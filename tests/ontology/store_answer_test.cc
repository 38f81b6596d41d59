// Answering a prompt on the real stores (SQLite, PostgreSQL): one transaction that takes the
// prompt's own observations only, and that a failure or a crash before its
// commit leaves as if it had never started.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/ontology/store_backends.h"

namespace kenning::ontology {
namespace {

const Actor kRobot{"robot-1", "robot"};

class StoreAnswerTest : public StoreTest {
 protected:
  void SetUp() override {
    StoreTest::SetUp();
    if (!IsSkipped() && !HasFatalFailure()) store_ = OpenStore();
  }

  int64_t NewPrompt(float x, const std::string& session = "s1") {
    PromptDraft d;
    d.robot = "robot-1";
    d.session = session;
    d.embedding = {x, 0.0f};
    d.embedder = "toy";
    auto p = store_->CreatePrompt(d, kRobot);
    EXPECT_TRUE(p.ok()) << p.status().ToString();
    return p.ok() ? p->id : 0;
  }
  StatusOr<int64_t> Observe(int64_t prompt, float x, const std::string& session = "s1") {
    return store_->AddObservation({"robot-1", session, "", {x, 1.0f}, "toy", "a", prompt}, kRobot);
  }
  //! Labels every observation `competent` and keeps what it was given.
  PropagateAnswer LabelAll(std::vector<Observation>* seen) {
    return [seen](const FeedbackPrompt& p, const std::vector<Observation>& observations)
               -> StatusOr<std::vector<ExperienceDraft>> {
      *seen = observations;
      std::vector<ExperienceDraft> drafts;
      for (const Observation& o : observations) {
        drafts.push_back({p.skill, o.embedding, o.embedder, *p.answer,
                          ExperienceSource::kPropagated, p.id, "prompt-" + std::to_string(p.id),
                          o.robot, o.session});
      }
      return drafts;
    };
  }
  //! How many audit rows have `action` for entity id `id`.
  int AuditRows(const std::string& action, const std::string& id) {
    int n = 0;
    EXPECT_TRUE(store_
                    ->QueryAudit({.action = action, .entity_id = id},
                                 [&](const AuditRecord&) { return ++n, true; })
                    .ok());
    return n;
  }
  //! Nothing of an answer to `prompt` is stored: it is pending, its
  //! `observations` observations wait, the memory is empty, no answer row.
  void ExpectUnanswered(int64_t prompt, int observations) {
    EXPECT_EQ(store_->GetPrompt(prompt)->status, PromptStatus::kPending);
    EXPECT_EQ(store_->GetPrompt(prompt)->experience_id, std::nullopt);
    EXPECT_TRUE(store_->ListExperiences("default")->empty());
    EXPECT_EQ(Raw()->Text("SELECT count(*) FROM observations WHERE prompt_id = " +
                          std::to_string(prompt)),
              std::to_string(observations));
    EXPECT_EQ(AuditRows("prompt.answer", std::to_string(prompt)), 0);
    auto verified = store_->VerifyAudit();
    ASSERT_TRUE(verified.ok());
    EXPECT_TRUE(verified->ok) << verified->message;
  }

  std::unique_ptr<Store> store_;
};

TEST_P(StoreAnswerTest, AnAnswerTakesTheObservationsThatJoinedItsPromptOnly) {
  const int64_t a = NewPrompt(0), b = NewPrompt(5);
  const int64_t a1 = *Observe(a, 0.1f), b1 = *Observe(b, 5.1f);
  const int64_t a2 = *Observe(a, 0.2f, "s2");  // joined from another session of the robot
  {
    // A row of schema version 2, which named no prompt, in a's session.
    auto raw = Raw();
    raw->Exec(
        "INSERT INTO observations (robot, session, skill, dim, embedder, embedding, "
        "assessment_id, observed_at) VALUES ('robot-1', 's1', 'default', 2, 'toy', " +
        raw->Bytes("0000404000000000") + ", 'old', '2024-01-01T00:00:00.000Z')");  // (3, 0)
  }
  const int64_t legacy = a2 + 1;

  std::vector<Observation> seen;
  auto answered = store_->AnswerPrompt(a, {true, "lab"}, LabelAll(&seen), kAlice);
  ASSERT_TRUE(answered.ok()) << answered.status().ToString();
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0].id, a1);
  EXPECT_EQ(seen[0].prompt_id, a);
  EXPECT_EQ(seen[0].embedding, (std::vector<float>{0.1f, 1.0f}));
  EXPECT_EQ(seen[1].id, a2);
  EXPECT_EQ(seen[1].session, "s2");
  EXPECT_EQ(seen[2].id, legacy);
  EXPECT_EQ(seen[2].prompt_id, std::nullopt);
  EXPECT_EQ(seen[2].embedding, (std::vector<float>{3.0f, 0.0f}));
  EXPECT_EQ(answered->observations, (std::vector<int64_t>{a1, a2, legacy}));
  ASSERT_EQ(answered->propagated.size(), 3u);
  EXPECT_EQ(answered->prompt.status, PromptStatus::kAnswered);
  EXPECT_EQ(answered->prompt.answered_by, "alice");

  // The memory: a's frame (human) and its three frames (propagated), by id.
  auto memory = store_->ListExperiences("default");
  ASSERT_EQ(memory->size(), 4u);
  EXPECT_EQ((*memory)[0].id, *answered->prompt.experience_id);
  EXPECT_EQ((*memory)[0].source, ExperienceSource::kHuman);
  EXPECT_EQ((*memory)[0].embedding, (std::vector<float>{0.0f, 0.0f}));
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ((*memory)[i].id, answered->propagated[i - 1]);
    EXPECT_EQ((*memory)[i].source, ExperienceSource::kPropagated);
    EXPECT_EQ((*memory)[i].prompt_id, a);
    EXPECT_EQ((*memory)[i].created_by, "alice");
  }
  EXPECT_EQ((*memory)[2].session, "s2");
  // One audit row names the whole answer.
  EXPECT_EQ(AuditRows("prompt.answer", std::to_string(a)), 1);

  // b's frame was left for b's answer.
  auto second = store_->AnswerPrompt(b, {false, ""}, LabelAll(&seen), kAlice);
  ASSERT_TRUE(second.ok()) << second.status().ToString();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].id, b1);
  EXPECT_EQ(seen[0].embedding, (std::vector<float>{5.1f, 1.0f}));
  EXPECT_EQ(store_->ListExperiences("default")->size(), 6u);
  EXPECT_EQ(Raw()->Text("SELECT count(*) FROM observations"), "0");

  // What each answer added, as another replica reads it: a's four, b's two.
  auto of_a = store_->ListPromptExperiences(a);
  ASSERT_TRUE(of_a.ok()) << of_a.status().ToString();
  std::vector<int64_t> ids;
  for (const MemoryExperience& e : *of_a) ids.push_back(e.id);
  std::vector<int64_t> want = {*answered->prompt.experience_id};
  want.insert(want.end(), answered->propagated.begin(), answered->propagated.end());
  EXPECT_EQ(ids, want);
  ASSERT_EQ(store_->ListPromptExperiences(b)->size(), 2u);
  EXPECT_EQ(store_->ListPromptExperiences(b)->front().embedding, (std::vector<float>{5.0f, 0.0f}));
  // A retracted answer added nothing any more.
  ASSERT_TRUE(store_->RetractAnswer(a, "wrong place", kAlice).ok());
  EXPECT_TRUE(store_->ListPromptExperiences(a)->empty());
  EXPECT_EQ(store_->ListPromptExperiences(b)->size(), 2u);
}

TEST_P(StoreAnswerTest, AnObservationJoinsOnlyAPendingPrompt) {
  const int64_t a = NewPrompt(0);
  ASSERT_TRUE(store_->AnswerPrompt(a, {true, ""}, kAlice).ok());
  auto late = Observe(a, 0.1f);
  EXPECT_EQ(late.status().code(), StatusCode::kFailedPrecondition) << late.status().ToString();
  EXPECT_NE(late.status().message().find("needs a prompt of its own"), std::string::npos);
  EXPECT_EQ(Observe(a + 100, 0.1f).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(Raw()->Text("SELECT count(*) FROM observations"), "0");
}

// A failure after the answer, the human experience and the prompt's status
// were written in the transaction: none of them stays, and the same answer
// succeeds afterwards, with the observations.
TEST_P(StoreAnswerTest, AFailedAnswerLeavesNothingAndCanBeSentAgain) {
  const int64_t a = NewPrompt(0);
  ASSERT_TRUE(Observe(a, 0.1f).ok());
  ASSERT_TRUE(Observe(a, 0.2f).ok());
  auto refused = store_->AnswerPrompt(
      a, {true, ""},
      [](const FeedbackPrompt& p,
         const std::vector<Observation>&) -> StatusOr<std::vector<ExperienceDraft>> {
        EXPECT_EQ(p.status, PromptStatus::kAnswered);  // already updated inside
        return UnavailableError("the labels could not be made");
      },
      kAlice);
  EXPECT_EQ(refused.status().code(), StatusCode::kUnavailable);
  ExpectUnanswered(a, 2);

  // A propagated experience without an embedding is refused the same way.
  auto bad = store_->AnswerPrompt(
      a, {true, ""},
      [](const FeedbackPrompt&,
         const std::vector<Observation>&) -> StatusOr<std::vector<ExperienceDraft>> {
        return std::vector<ExperienceDraft>{ExperienceDraft{}};
      },
      kAlice);
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  ExpectUnanswered(a, 2);

  std::vector<Observation> seen;
  auto answered = store_->AnswerPrompt(a, {true, ""}, LabelAll(&seen), kAlice);
  ASSERT_TRUE(answered.ok()) << answered.status().ToString();
  EXPECT_EQ(seen.size(), 2u);
  EXPECT_EQ(answered->propagated.size(), 2u);
  EXPECT_EQ(store_->ListExperiences("default")->size(), 3u);
  EXPECT_EQ(AuditRows("prompt.answer", std::to_string(a)), 1);
}

// kill -9 in the middle of the answer's transaction (a child process dies
// after the answer and the first labels were written, before the commit):
// the store reopens with the prompt pending and its observations waiting, and
// the retry succeeds.
TEST_P(StoreAnswerTest, ACrashBeforeTheCommitLeavesTheAnswerToRetry) {
  const int64_t a = NewPrompt(0);
  for (float x : {0.1f, 0.2f, 0.3f}) ASSERT_TRUE(Observe(a, x).ok());
  store_.reset();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto store = TryOpenStore();
    if (!store.ok()) _exit(2);
    (void)(*store)->AnswerPrompt(
        a, {true, ""},
        [](const FeedbackPrompt&,
           const std::vector<Observation>&) -> StatusOr<std::vector<ExperienceDraft>> {
          _exit(0);  // the process ends inside the transaction
        },
        kAlice);
    _exit(3);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);

  store_ = OpenStore();
  ExpectUnanswered(a, 3);
  std::vector<Observation> seen;
  auto answered = store_->AnswerPrompt(a, {false, "retried"}, LabelAll(&seen), kAlice);
  ASSERT_TRUE(answered.ok()) << answered.status().ToString();
  EXPECT_EQ(seen.size(), 3u);
  auto memory = store_->ListExperiences("default");
  ASSERT_EQ(memory->size(), 4u);
  for (const MemoryExperience& e : *memory) EXPECT_FALSE(e.competent);
}

KENNING_STORE_TESTS(StoreAnswerTest);

}  // namespace
}  // namespace kenning::ontology
