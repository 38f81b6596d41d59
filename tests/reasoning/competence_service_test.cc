#include "reasoning/competence_service.h"

#include <gtest/gtest.h>

#include <stdlib.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "ontology/sqlite_store.h"
#include "tests/reasoning/toy_world.h"

namespace kenning::reasoning {
namespace {

namespace fs = std::filesystem;

// A visual space of three environments on a plane (office near the origin,
// kitchen at (0, 6), forest at (6, 0)) and a word space where forest lies on
// "nature"'s axis. The frames below are read off that picture.
class CompetenceServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // A folder of its own (mkdtemp), so suites of two build trees running at
    // once never share a store.
    std::string pattern = (fs::temp_directory_path() / "kenning-service-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << pattern << ": " << std::strerror(errno);
    dir_ = pattern;
    vectors_ = testing::ToyWords(dir_, "nature 0.9 0 0.1\nwoods 0.95 0.05 0\n");
    ASSERT_NE(vectors_, nullptr);
    semantic_ = std::make_unique<SemanticSpace>(*vectors_);
    OpenService();
  }
  void TearDown() override {
    service_.reset();
    store_.reset();
    fs::remove_all(dir_);
  }
  void OpenService() {
    service_.reset();
    store_.reset();
    auto store = ontology::SqliteStore::OpenDataDir(dir_ / "data");
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    store_ = *std::move(store);
    MethodConfig method = DefaultMethod();
    method.features = VisualFeatures::kRaw;  // points on a plane, not directions
    method.memory_index = index_;
    ServiceOptions options = testing::ToyServiceOptions(method, semantic_.get());
    options.max_sessions = max_sessions_;
    auto service = CompetenceService::Create(*store_, std::move(options));
    ASSERT_TRUE(service.ok()) << service.status().ToString();
    service_ = *std::move(service);
  }
  Assessment At(float x, float y, const std::string& session = "drive-1",
                const std::string& skill = "") {
    Frame f;
    f.robot = "r1";
    f.session = session;
    f.skill = skill;
    f.embedding = (search::Vector(2) << x, y).finished();
    auto a = service_->Assess(f, actor_);
    EXPECT_TRUE(a.ok()) << a.status().ToString();
    return a.ok() ? *a : Assessment{};
  }

  fs::path dir_;
  std::unique_ptr<wordvec::WordVectors> vectors_;
  std::unique_ptr<SemanticSpace> semantic_;
  std::unique_ptr<ontology::SqliteStore> store_;
  std::unique_ptr<CompetenceService> service_;
  size_t max_sessions_ = 4096;
  MemoryIndexConfig index_;
  ontology::Actor actor_{"r1", "robot"};
  ontology::Actor expert_{"alice", "expert"};
};

TEST_F(CompetenceServiceTest, UnknownPlaceAsksOnceAndLearnsFromTheAnswer) {
  Assessment first = At(0.2, 0.2);
  EXPECT_EQ(first.decision.action, Action::kAskHuman);
  EXPECT_DOUBLE_EQ(first.known.p_known, 0.0);  // empty memory
  ASSERT_TRUE(first.prompt.has_value());
  EXPECT_TRUE(first.prompt->created);
  EXPECT_EQ(first.versions.method, "default");

  // A second frame of the same office joins the open prompt instead of a new one.
  Assessment second = At(0.3, 0.25);
  ASSERT_TRUE(second.prompt.has_value());
  EXPECT_EQ(second.prompt->id, first.prompt->id);
  EXPECT_FALSE(second.prompt->created);

  auto answered = service_->Answer(first.prompt->id, true, "fine here", expert_);
  ASSERT_TRUE(answered.ok()) << answered.status().ToString();
  EXPECT_EQ(answered->propagated, 1);  // the joined frame, labelled by the answer

  Assessment after = At(0.25, 0.3);
  EXPECT_EQ(after.decision.action, Action::kContinue);
  EXPECT_EQ(after.known.verdict, Verdict::kCompetent);
  EXPECT_FALSE(after.prompt.has_value());

  // Answering again is a conflict.
  EXPECT_EQ(service_->Answer(first.prompt->id, false, "", expert_).status().code(),
            StatusCode::kConflict);
}

// Every confidently known frame makes its session's last endpoint; a robot
// choosing a new session id per drive must not grow the service without bound.
TEST_F(CompetenceServiceTest, RemembersTheMostRecentSessionsOnly) {
  max_sessions_ = 8;
  OpenService();
  Assessment first = At(0.2, 0.2, "teach");
  ASSERT_TRUE(first.prompt.has_value());
  ASSERT_TRUE(service_->Answer(first.prompt->id, true, "", expert_).ok());
  EXPECT_EQ(service_->session_count(), 1u);  // the answer is the teaching session's endpoint
  for (int i = 0; i < 20; ++i) {
    Assessment a = At(0.25, 0.25, "drive-" + std::to_string(i));
    EXPECT_EQ(a.known.verdict, Verdict::kCompetent);
    EXPECT_LE(service_->session_count(), 8u);
    if (i == 6) {
      EXPECT_EQ(service_->session_count(), 8u);  // teach + drive-0..6: at the cap
    }
    if (i == 7) {
      EXPECT_EQ(service_->session_count(), 7u);  // one past: down to 8 − 8/8
    }
  }
  // From there it alternates 8, 7: every odd drive drops one past the cap
  // to 7, so after drive-19, 7 remain (drive-13..19).
  EXPECT_EQ(service_->session_count(), 7u);
  // A session seen again is updated, not added.
  At(0.3, 0.2, "drive-19");
  EXPECT_EQ(service_->session_count(), 7u);
}

// Graphs for a large memory are built off the request path and published
// when ready; a restart rebuilds them the same way.
TEST_F(CompetenceServiceTest, LargeMemoriesAreIndexedInTheBackground) {
  index_.approximate_above = 2;
  index_.tail_limit = 0;
  index_.build_threads = 1;  // one insertion order, one graph
  OpenService();
  auto teach = [&](float x, float y, const std::string& session, bool competent) {
    Assessment a = At(x, y, session);
    ASSERT_TRUE(a.prompt.has_value()) << session;
    ASSERT_TRUE(service_->Answer(a.prompt->id, competent, "", expert_).ok());
  };
  teach(0.2, 0.2, "office", true);
  teach(0.2, 6.2, "kitchen", false);
  service_->WaitForIndexing();
  // Two experiences: at the threshold, searched exactly.
  EXPECT_FALSE(service_->snapshot()->Skill("default").memory->approximate());
  EXPECT_EQ(service_->index_counts().built, 0u);
  teach(6.2, 0.2, "forest", false);
  service_->WaitForIndexing();
  const Memory& memory = *service_->snapshot()->Skill("default").memory;
  EXPECT_EQ(memory.size(), 3u);
  EXPECT_EQ(memory.indexed_rows(), 3u);
  EXPECT_EQ(service_->index_counts().built, 1u);
  EXPECT_EQ(service_->index_counts().failed, 0u);
  EXPECT_EQ(At(0.3, 0.3, "check").known.verdict, Verdict::kCompetent);
  EXPECT_EQ(At(0.3, 6.3, "check").known.verdict, Verdict::kIncompetent);

  OpenService();  // the restart loads three experiences and indexes them again
  service_->WaitForIndexing();
  EXPECT_EQ(service_->snapshot()->Skill("default").memory->indexed_rows(), 3u);
  EXPECT_EQ(service_->index_counts().built, 1u);
  EXPECT_EQ(At(6.3, 0.3, "check").known.verdict, Verdict::kIncompetent);
}

TEST_F(CompetenceServiceTest, IncompetentAnswerLeadsToRequestAssistanceAndSurvivesRestart) {
  Assessment forest = At(6.2, 0.2);
  ASSERT_TRUE(forest.prompt.has_value());
  ASSERT_TRUE(service_->Answer(forest.prompt->id, false, "", expert_).ok());
  EXPECT_EQ(At(6.3, 0.1).decision.action, Action::kRequestAssistance);

  OpenService();  // a restart rebuilds the memory from the store
  Assessment again = At(6.1, 0.3);
  EXPECT_EQ(again.decision.action, Action::kRequestAssistance);
  EXPECT_EQ(again.known.verdict, Verdict::kIncompetent);
  // The office is still unknown.
  EXPECT_EQ(At(0.2, 0.2).decision.action, Action::kAskHuman);
}

TEST_F(CompetenceServiceTest, ExpertStatementExplainsWithForestAndNature) {
  ontology::StatementDraft draft;
  draft.polarity = ontology::Polarity::kNotCompetent;
  draft.concept_text = "nature";
  draft.source_text = "not competent in nature";
  ASSERT_TRUE(store_->CreateStatement(draft, expert_).ok());
  ASSERT_TRUE(service_->ReloadKnowledge().ok());

  Assessment forest = At(6.2, 0.3);
  EXPECT_EQ(forest.decision.action, Action::kRequestAssistance);
  EXPECT_EQ(forest.decision.source, "expert");
  EXPECT_EQ(forest.expert.explanation.environment, "forest");
  EXPECT_EQ(forest.expert.explanation.statement, "not competent in nature");
  // cos(nature, forest) = 0.9 / sqrt(0.82), calibrated over the three
  // environments to the weight 0.372489 (tests/server/knowledge_api_test.cc
  // works it out); the frame is all forest, so that is p.
  const ExpertEvidence& e = forest.expert.explanation;
  EXPECT_EQ(e.rule, "sum");
  ASSERT_FALSE(e.terms.empty());
  EXPECT_EQ(e.terms[0].environment, "forest");
  EXPECT_NEAR(e.terms[0].semantic, 0.372489, 1e-5);
  EXPECT_GT(e.terms[0].visual, 0.99);
  EXPECT_NEAR(e.p, 0.372489, 2e-3);
  EXPECT_NEAR(e.visual * e.semantic, e.p, 1e-12);

  // The office has nothing to do with nature: nobody knows, ask.
  EXPECT_EQ(At(0.2, 0.2).decision.action, Action::kAskHuman);

  auto preview = service_->Preview("woods", false, "not competent in woods", "");
  ASSERT_TRUE(preview.ok()) << preview.status().ToString();
  EXPECT_EQ(preview->environments.front().evidence.environment, "forest");
}

TEST_F(CompetenceServiceTest, RejectsBadFrames) {
  Frame f;
  f.robot = "r1";
  f.embedding = search::Vector::Zero(3);
  EXPECT_EQ(service_->Assess(f, actor_).status().code(), StatusCode::kInvalidArgument);
  f.embedding = (search::Vector(2) << std::nanf(""), 0).finished();
  EXPECT_EQ(service_->Assess(f, actor_).status().code(), StatusCode::kInvalidArgument);
  f.embedding = search::Vector::Zero(2);
  f.robot = "";
  EXPECT_EQ(service_->Assess(f, actor_).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(service_->Answer(12345, true, "", expert_).status().code(), StatusCode::kNotFound);
}

TEST_F(CompetenceServiceTest, SkillsKeepSeparateMemories) {
  Assessment a = At(0.2, 0.2, "d", "person detection");
  ASSERT_TRUE(a.prompt.has_value());
  ASSERT_TRUE(service_->Answer(a.prompt->id, true, "", expert_).ok());
  EXPECT_EQ(At(0.2, 0.25, "d", "person detection").decision.action, Action::kContinue);
  EXPECT_EQ(At(0.2, 0.25, "d", "").decision.action, Action::kAskHuman);
}

// Once the graph places an environment under a concept, the graph defines the
// concept: kitchen's word similarity to "nature" (cos = 0.06 / (1 · sqrt(0.82))
// ≈ 0.066, calibrated to the weight 0.086313) no longer counts, forest gets 1
// through the path.
TEST_F(CompetenceServiceTest, GraphMembershipDefinesTheConcept) {
  auto before = service_->Preview("nature", false, "not competent in nature", "");
  ASSERT_TRUE(before.ok()) << before.status().ToString();
  double kitchen_before = -1;
  for (const auto& p : before->environments) {
    if (p.evidence.environment == "kitchen") kitchen_before = p.evidence.semantic;
  }
  EXPECT_NEAR(kitchen_before, 0.086313, 1e-5);

  auto merged =
      store_->MergeGraph({{"nature", "", {}, ontology::ConceptKind::kEnvironment},
                          {"forest", "", {}, ontology::ConceptKind::kEnvironment}},
                         {{"forest", "nature", ontology::RelationType::kIsA, {}}}, expert_);
  ASSERT_TRUE(merged.ok()) << merged.status().ToString();
  auto after = service_->Preview("nature", false, "not competent in nature", "");
  ASSERT_TRUE(after.ok()) << after.status().ToString();
  for (const auto& p : after->environments) {
    const ExpertEvidence& e = p.evidence;
    if (e.environment == "forest") {
      EXPECT_EQ(e.semantic, 1.0);
      EXPECT_NE(e.path.find("forest is_a nature"), std::string::npos) << e.path;
    } else {
      EXPECT_EQ(e.semantic, 0.0) << e.environment;
      EXPECT_NE(e.path.find("not under nature"), std::string::npos) << e.path;
    }
  }
}

}  // namespace
}  // namespace kenning::reasoning

namespace kenning::reasoning {
namespace {

// Readers never wait for writers and never see a half-applied update: three
// threads assess while answers and statement edits arrive on this one.
TEST_F(CompetenceServiceTest, AssessmentsRunWhileAnswersAndEditsArrive) {
  std::atomic<bool> stop{false};
  std::atomic<int> failures{0}, assessed{0};
  std::vector<std::thread> readers;
  for (int t = 0; t < 3; ++t) {
    readers.emplace_back([&, t] {
      Frame f;
      f.robot = "reader" + std::to_string(t);
      f.session = "s";
      int i = 0;
      while (!stop.load()) {
        float x = (i++ % 2 == 0) ? 6.2f : 0.2f;
        f.embedding = (search::Vector(2) << x, 0.25f).finished();
        auto a = service_->Assess(f, actor_);
        if (!a.ok() || a->known.p_known < 0 || a->known.p_known > 1 ||
            std::abs(a->decision.competence) > 1) {
          failures++;
        }
        assessed++;
      }
    });
  }
  // The writer: answer the office competent, the forest not, then a statement.
  Assessment office = At(0.2, 0.2, "w");
  Assessment forest = At(6.2, 0.2, "w");
  ASSERT_TRUE(office.prompt && forest.prompt);
  ASSERT_TRUE(service_->Answer(office.prompt->id, true, "", expert_).ok());
  ASSERT_TRUE(service_->Answer(forest.prompt->id, false, "", expert_).ok());
  ontology::StatementDraft draft;
  draft.concept_text = "nature";
  ASSERT_TRUE(store_->CreateStatement(draft, expert_).ok());
  ASSERT_TRUE(service_->ReloadKnowledge().ok());
  while (assessed.load() < 60) std::this_thread::yield();
  stop = true;
  for (auto& r : readers) r.join();
  EXPECT_EQ(failures.load(), 0);
  // Every update is visible to the next reader.
  EXPECT_EQ(At(0.3, 0.2, "w").decision.action, Action::kContinue);
  EXPECT_EQ(At(6.3, 0.2, "w").decision.action, Action::kRequestAssistance);
  EXPECT_EQ(service_->snapshot()->Skill("default").expert->statement_count(), 1u);
}

}  // namespace
}  // namespace kenning::reasoning
