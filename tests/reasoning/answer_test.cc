// Answers with several prompts open in one robot session: each prompt labels
// the frames that joined it and no others, whatever the order of the answers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "ontology/sqlite_store.h"
#include "reasoning/competence_service.h"
#include "tests/ontology/temp_dir.h"
#include "tests/reasoning/toy_world.h"

namespace kenning::reasoning {
namespace {

namespace fs = std::filesystem;

// The paper's method on a plane: three reference environments, each four
// images at the corners of a 0.5 square (office at the origin, kitchen at
// (0, 6), forest at (6, 0)). Every image's nearest other image is 0.5 away,
// so S*² = 0.5² / ln 2 (in the embedder's units; the space's scale cancels)
// and one frame knows another at distance d with P = exp(−d² ln 2 / 0.25) =
// 2^(−4d²): at least 0.5, the known threshold, exactly when d ≤ 0.5.
class AnswerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    vectors_ = testing::ToyWords(dir_);
    ASSERT_NE(vectors_, nullptr);
    semantic_ = std::make_unique<SemanticSpace>(*vectors_);
    auto store = ontology::SqliteStore::OpenDataDir(dir_ / "data");
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    store_ = *std::move(store);
    auto service = CompetenceService::Create(
        *store_, testing::ToyServiceOptions(PaperMethod(), semantic_.get()));
    ASSERT_TRUE(service.ok()) << service.status().ToString();
    service_ = *std::move(service);
    const SpaceCalibration& cal = service_->snapshot()->calibration;
    ASSERT_NEAR(cal.kernel_width * cal.scale, 0.5 / std::sqrt(std::log(2.0)), 1e-6);
  }
  void TearDown() override {
    service_.reset();
    store_.reset();
  }
  //! Assesses (x, y) in session "drive"; the prompt it raised or joined.
  PromptRef At(float x, float y) {
    Frame f;
    f.robot = "r1";
    f.session = "drive";
    f.embedding = (search::Vector(2) << x, y).finished();
    auto a = service_->Assess(f, {"r1", "robot"});
    EXPECT_TRUE(a.ok()) << a.status().ToString();
    EXPECT_TRUE(a.ok() && a->prompt.has_value()) << "(" << x << ", " << y << ") raised nothing";
    return a.ok() && a->prompt ? *a->prompt : PromptRef{};
  }
  //! The propagated experiences of `prompt` as {(x, y) -> competent}.
  std::map<std::pair<float, float>, bool> Propagated(int64_t prompt) {
    std::map<std::pair<float, float>, bool> out;
    auto memory = store_->ListExperiences("default");
    EXPECT_TRUE(memory.ok());
    for (const auto& e : *memory) {
      if (e.source != ontology::ExperienceSource::kPropagated || e.prompt_id != prompt) continue;
      out[{e.embedding[0], e.embedding[1]}] = e.competent;
    }
    return out;
  }
  int64_t Answer(int64_t prompt, bool competent) {
    auto answered = service_->Answer(prompt, competent, "", {"alice", "expert"});
    EXPECT_TRUE(answered.ok()) << answered.status().ToString();
    return answered.ok() ? answered->propagated : -1;
  }

  //! Two places 3 apart, a prompt at each, two frames joining each; then
  //! the answers: office (A) competent, the far place (B) not, A first when
  //! `a_first`.
  void TwoOpenPrompts(bool a_first) {
    const PromptRef a = At(0, 0);  // the memory is empty: a prompt
    const PromptRef b = At(3, 0);  // 3 from a: P = 2^−36, a prompt of its own
    ASSERT_TRUE(a.created && b.created);
    EXPECT_EQ(At(0.3f, 0).id, a.id);   // d(a) = 0.3, d(b) = 2.7
    EXPECT_EQ(At(3, 0.4f).id, b.id);   // d(b) = 0.4
    EXPECT_EQ(At(0, -0.2f).id, a.id);  // d(a) = 0.2
    EXPECT_EQ(At(2.7f, 0).id, b.id);   // d(b) = 0.3
    // The first answer has no previous endpoint in the session: it labels
    // its frames it knows itself (all of them, d ≤ 0.5). The second has the
    // first as previous endpoint; each of its frames is nearer its own
    // prompt (d² 0.16 and 0.09 against 9.16 and 7.29 to a; 0.09 and 0.04
    // against 7.29 and 9.04 to b), so it takes that prompt's label too.
    const std::map<std::pair<float, float>, bool> a_frames = {{{0.3f, 0}, true},
                                                              {{0, -0.2f}, true}};
    const std::map<std::pair<float, float>, bool> b_frames = {{{3, 0.4f}, false},
                                                              {{2.7f, 0}, false}};
    if (a_first) {
      EXPECT_EQ(Answer(a.id, true), 2);
      EXPECT_EQ(Propagated(a.id), a_frames);
      EXPECT_EQ(Answer(b.id, false), 2);
    } else {
      EXPECT_EQ(Answer(b.id, false), 2);
      EXPECT_EQ(Propagated(b.id), b_frames);
      EXPECT_EQ(Answer(a.id, true), 2);
    }
    EXPECT_EQ(Propagated(a.id), a_frames);
    EXPECT_EQ(Propagated(b.id), b_frames);
    EXPECT_EQ(store_->ListExperiences("default")->size(), 6u);  // 2 answers + 4 frames
    EXPECT_EQ(service_->snapshot()->Skill("default").memory->size(), 6u);
  }

  ontology::TempDir tmp_;  // removed after every member below
  fs::path dir_ = tmp_.path();
  std::unique_ptr<wordvec::WordVectors> vectors_;
  std::unique_ptr<SemanticSpace> semantic_;
  std::unique_ptr<ontology::SqliteStore> store_;
  std::unique_ptr<CompetenceService> service_;
};

TEST_F(AnswerTest, TwoOpenPromptsInOneSessionAnsweredInOrder) { TwoOpenPrompts(true); }

TEST_F(AnswerTest, TwoOpenPromptsInOneSessionAnsweredInReverse) { TwoOpenPrompts(false); }

// A frame that two open prompts would both know joins the one it is most
// like, not the older one.
TEST_F(AnswerTest, AFrameNearTwoOpenPromptsJoinsTheNearer) {
  const PromptRef a = At(0, 0);
  const PromptRef c = At(0.8f, 0);  // d(a) = 0.8: P = 2^−2.56 = 0.17, a prompt of its own
  ASSERT_TRUE(a.created && c.created);
  EXPECT_EQ(At(0.45f, 0).id, c.id);  // P(a) = 2^−0.81 = 0.57, P(c) = 2^−0.49 = 0.71
  EXPECT_EQ(At(0.3f, 0).id, a.id);   // P(a) = 2^−0.36 = 0.78, P(c) = 2^−1 = 0.5
  EXPECT_EQ(Answer(c.id, false), 1);
  EXPECT_EQ(Propagated(c.id), (std::map<std::pair<float, float>, bool>{{{0.45f, 0}, false}}));
  // The previous endpoint is c (0.8, 0): (0.3, 0) is 0.5 from it, 0.3 from a.
  EXPECT_EQ(Answer(a.id, true), 1);
  EXPECT_EQ(Propagated(a.id), (std::map<std::pair<float, float>, bool>{{{0.3f, 0}, true}}));
}

// Another service on the same store, as another replica on one database:
// its answers, prompts and retractions reach this one through ApplyRemote
// (what server/fleet_sync.h calls with the store's change log), and a frame
// that meets a prompt answered there before this service heard of it raises
// a prompt of its own instead of failing.
TEST_F(AnswerTest, AnotherReplicasPromptsAndAnswersApplyHere) {
  const PromptRef a = At(0, 0);
  ASSERT_TRUE(a.created);
  auto other_store = ontology::SqliteStore::OpenDataDir(dir_ / "data");
  ASSERT_TRUE(other_store.ok()) << other_store.status().ToString();
  auto other = CompetenceService::Create(
      **other_store, testing::ToyServiceOptions(PaperMethod(), semantic_.get()));
  ASSERT_TRUE(other.ok()) << other.status().ToString();
  ASSERT_TRUE((*other)->Answer(a.id, true, "", {"alice", "expert"}).ok());

  // 0.3 from a (P = 0.78): it would join a, which the store says is answered.
  const PromptRef near_a = At(0.3f, 0);
  EXPECT_TRUE(near_a.created);
  EXPECT_NE(near_a.id, a.id);
  EXPECT_EQ(service_->snapshot()->Skill("default").memory->size(), 0u);
  // Named twice, as when the batch of changes holds its raising and its answer.
  auto applied = service_->ApplyRemote({.prompts = {a.id, a.id}});
  ASSERT_TRUE(applied.ok()) << applied.status().ToString();
  ASSERT_EQ(applied->size(), 1u);
  EXPECT_EQ((*applied)[0].status, ontology::PromptStatus::kAnswered);
  EXPECT_EQ(service_->snapshot()->Skill("default").memory->size(), 1u);  // a's answer
  ASSERT_TRUE(service_->ApplyRemote({.prompts = {a.id}}).ok());          // again: nothing new
  EXPECT_EQ(service_->snapshot()->Skill("default").memory->size(), 1u);

  // A prompt the other raised, at (3, 0), is joined here once applied.
  Frame far;
  far.robot = "r1";
  far.session = "drive";
  far.embedding = (search::Vector(2) << 3, 0).finished();
  auto raised = (*other)->Assess(far, {"r1", "robot"});
  ASSERT_TRUE(raised.ok() && raised->prompt && raised->prompt->created);
  ASSERT_TRUE(service_->ApplyRemote({.prompts = {raised->prompt->id}}).ok());
  const PromptRef joined = At(3, 0.2f);  // d = 0.2
  EXPECT_FALSE(joined.created);
  EXPECT_EQ(joined.id, raised->prompt->id);

  // The other takes a's answer back: the memory forgets it here too.
  ASSERT_TRUE((*other)->Retract(a.id, "wrong", {"alice", "expert"}).ok());
  ASSERT_TRUE(service_->ApplyRemote({.prompts = {a.id}, .retracted = {a.id}}).ok());
  EXPECT_EQ(service_->snapshot()->Skill("default").memory->size(), 0u);
  other->reset();
}

}  // namespace
}  // namespace kenning::reasoning
