#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "ontology/clock.h"
#include "tests/ontology/store_backends.h"

namespace kenning::ontology {
namespace {

class StoreMemoryTest : public StoreTest {};

const Actor kRobot{"robot-1", "robot"};

PromptDraft Prompt(std::vector<float> embedding, std::string session = "s1") {
  PromptDraft d;
  d.robot = "robot-1";
  d.skill = "person detection";
  d.session = std::move(session);
  d.thumbnail_jpeg = std::string("\xFF\xD8\xFF\x00jpeg", 8);
  d.embedding = std::move(embedding);
  d.embedder = "mobilenetv2-int8@1";
  d.p_known = 0.25;
  d.context_json = R"({"battery": 0.8})";
  return d;
}

TEST_P(StoreMemoryTest, AnsweringAPromptAddsOneHumanExperience) {
  auto store = OpenStore();
  auto prompt = store->CreatePrompt(Prompt({0.5f, -1.25f, 3.0f}), kRobot);
  ASSERT_TRUE(prompt.ok()) << prompt.status().ToString();
  EXPECT_EQ(prompt->status, PromptStatus::kPending);
  EXPECT_EQ(prompt->thumbnail_jpeg.size(), 8u);
  EXPECT_EQ(prompt->embedding, (std::vector<float>{0.5f, -1.25f, 3.0f}));

  auto answered = store->AnswerPrompt(prompt->id, {false, "too dark"}, kAlice);
  ASSERT_TRUE(answered.ok()) << answered.status().ToString();
  EXPECT_EQ(answered->status, PromptStatus::kAnswered);
  EXPECT_EQ(answered->answer, false);
  EXPECT_EQ(answered->answered_by, "alice");
  ASSERT_TRUE(answered->experience_id.has_value());
  EXPECT_EQ(*store->GetPrompt(prompt->id), *answered);

  auto memory = store->ListExperiences("person detection");
  ASSERT_TRUE(memory.ok());
  ASSERT_EQ(memory->size(), 1u);
  const MemoryExperience& e = memory->front();
  EXPECT_EQ(e.id, *answered->experience_id);
  EXPECT_FALSE(e.competent);
  EXPECT_EQ(e.source, ExperienceSource::kHuman);
  EXPECT_EQ(e.prompt_id, prompt->id);
  EXPECT_EQ(e.embedding, prompt->embedding);
  EXPECT_EQ(e.robot, "robot-1");
  EXPECT_EQ(e.session, "s1");
  EXPECT_EQ(e.created_by, "alice");
  EXPECT_TRUE(store->ListExperiences("default")->empty());

  // A second answer is a conflict that names the first and changes nothing.
  auto again = store->AnswerPrompt(prompt->id, {true, ""}, kBob);
  EXPECT_EQ(again.status().code(), StatusCode::kConflict);
  EXPECT_NE(again.status().message().find("already answered by alice"), std::string::npos);
  EXPECT_EQ(store->ListExperiences("person detection")->size(), 1u);
  EXPECT_EQ(store->GetPrompt(prompt->id)->answer, false);
  EXPECT_EQ(store->AnswerPrompt(999, {true, ""}, kBob).status().code(), StatusCode::kNotFound);
}

TEST_P(StoreMemoryTest, ListsPromptsByStatusAndRobotNewestFirst) {
  auto store = OpenStore();
  int64_t first = store->CreatePrompt(Prompt({1.0f}), kRobot)->id;
  PromptDraft other = Prompt({2.0f});
  other.robot = "robot-2";
  int64_t second = store->CreatePrompt(other, {"robot-2", "robot"})->id;
  int64_t third = store->CreatePrompt(Prompt({3.0f}), kRobot)->id;
  ASSERT_TRUE(store->AnswerPrompt(third, {true, ""}, kAlice).ok());

  auto ids = [&](PromptFilter f) {
    std::vector<int64_t> out;
    auto prompts = store->ListPrompts(f);
    EXPECT_TRUE(prompts.ok());
    for (const FeedbackPrompt& p : *prompts) out.push_back(p.id);
    return out;
  };
  using V = std::vector<int64_t>;
  EXPECT_EQ(ids({}), (V{third, second, first}));
  EXPECT_EQ(ids({.status = PromptStatus::kPending}), (V{second, first}));
  EXPECT_EQ(ids({.status = PromptStatus::kPending, .robot = "robot-1"}), (V{first}));
  EXPECT_EQ(ids({.limit = 1}), (V{third}));
  EXPECT_TRUE(store->ListPrompts({})->front().embedding.empty());  // no blobs unless asked
  EXPECT_EQ(store->ListPrompts({.with_blobs = true})->front().embedding,
            (std::vector<float>{3.0f}));
}

TEST_P(StoreMemoryTest, RejectsBadPrompts) {
  auto store = OpenStore();
  EXPECT_EQ(store->CreatePrompt(Prompt({}), kRobot).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store->CreatePrompt(Prompt({1.0f, std::nanf("")}), kRobot).status().code(),
            StatusCode::kInvalidArgument);
  PromptDraft bad_context = Prompt({1.0f});
  bad_context.context_json = "[1, 2]";
  EXPECT_EQ(store->CreatePrompt(bad_context, kRobot).status().code(), StatusCode::kInvalidArgument);
  PromptDraft bad_p = Prompt({1.0f});
  bad_p.p_known = 1.5;
  EXPECT_EQ(store->CreatePrompt(bad_p, kRobot).status().code(), StatusCode::kInvalidArgument);
}

TEST_P(StoreMemoryTest, PropagatedBatchesCanBeRetracted) {
  auto store = OpenStore();
  std::vector<ExperienceDraft> batch;
  for (int i = 0; i < 3; ++i) {
    ExperienceDraft d;
    d.embedding = {static_cast<float>(i), 1.0f};
    d.competent = true;
    d.source = ExperienceSource::kPropagated;
    d.batch = "prompt-7";
    batch.push_back(d);
  }
  auto ids = store->AddExperiences(batch, kRobot);
  ASSERT_TRUE(ids.ok()) << ids.status().ToString();
  EXPECT_EQ(ids->size(), 3u);
  ExperienceDraft human;
  human.embedding = {9.0f, 9.0f};
  ASSERT_TRUE(store->AddExperience(human, kAlice).ok());
  EXPECT_EQ(store->ListExperiences("")->size(), 4u);  // "" is the default skill

  auto retracted = store->RetractBatch("prompt-7", kAlice);
  ASSERT_TRUE(retracted.ok());
  EXPECT_EQ(*retracted, 3);
  auto left = store->ListExperiences("default");
  ASSERT_EQ(left->size(), 1u);
  EXPECT_EQ(left->front().embedding, (std::vector<float>{9.0f, 9.0f}));
  EXPECT_EQ(store->RetractBatch("prompt-7", kAlice).status().code(), StatusCode::kNotFound);
}

TEST_P(StoreMemoryTest, TokensVerifyUntilRevokedOrExpired) {
  int64_t now = *ParseUtcMillis("2024-06-01T00:00:00Z");
  auto store = OpenStore([&] { return now; });
  auto token = store->CreateToken("robot-7", Role::kRobot, "2024-06-02", kAlice);
  ASSERT_TRUE(token.ok()) << token.status().ToString();
  // "kn_" + base64url of 32 bytes = 43 characters, all from the URL-safe alphabet.
  ASSERT_EQ(token->plaintext.size(), 3u + 43u);
  EXPECT_EQ(token->plaintext.find_first_not_of(
                "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_", 3),
            std::string::npos);
  EXPECT_EQ(token->token.expires_at, "2024-06-02T00:00:00.000Z");
  EXPECT_NE(store->CreateToken("robot-8", Role::kRobot, "", kAlice)->plaintext, token->plaintext);

  auto verified = store->VerifyToken(token->plaintext);
  ASSERT_TRUE(verified.ok());
  EXPECT_EQ(verified->name, "robot-7");
  EXPECT_EQ(verified->role, Role::kRobot);
  EXPECT_EQ(store->VerifyToken("kn_wrong").status().code(), StatusCode::kUnauthenticated);

  now = *ParseUtcMillis("2024-06-02T00:00:00Z");
  EXPECT_EQ(store->VerifyToken(token->plaintext).status().code(), StatusCode::kUnauthenticated);

  auto admin = store->CreateToken("root", Role::kAdmin, "", kAlice);
  ASSERT_TRUE(store->VerifyToken(admin->plaintext).ok());
  ASSERT_TRUE(store->RevokeToken(admin->token.id, kAlice).ok());
  auto revoked = store->VerifyToken(admin->plaintext);
  EXPECT_EQ(revoked.status().code(), StatusCode::kUnauthenticated);
  EXPECT_NE(revoked.status().message().find("revoked"), std::string::npos);
  EXPECT_EQ(store->RevokeToken(999, kAlice).code(), StatusCode::kNotFound);

  auto listed = store->ListTokens();
  ASSERT_EQ(listed->size(), 3u);
  EXPECT_FALSE((*listed)[2].revoked_at.empty());
  EXPECT_EQ(store->CreateToken("x", Role::kRobot, "tomorrow", kAlice).status().code(),
            StatusCode::kInvalidArgument);
}

TEST_P(StoreMemoryTest, ReferenceSetRoundTripsAndBecomesConcepts) {
  auto store = OpenStore();
  ASSERT_TRUE(
      store->CreateConcept({"forest", "", {"woods"}, ConceptKind::kEnvironment}, kAlice).ok());
  ReferenceSetRecord set;
  set.dataset = "scene15/train";
  set.visual_embedder = "mobilenetv2-int8@1";
  set.semantic_embedder = "glove-100d@1";
  set.visual_dim = 2;
  set.semantic_dim = 3;
  set.environments = {
      {"forest", "forest", 2, {1, 2, 3, 4}, {0.1f, 0.2f, 0.3f}, {"f1.jpg", "f2.jpg"}},
      {"living room", "living room", 1, {5, 6}, {}, {}},
  };
  auto id = store->SaveReferenceSet(set, kAlice);
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  auto loaded = store->LoadReferenceSet();
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  set.id = *id;
  set.created_by = "alice";
  set.created_at = loaded->created_at;
  EXPECT_EQ(*loaded, set);
  auto graph = store->LoadGraph();
  EXPECT_EQ(graph->Find("woods")->kind, ConceptKind::kReference);
  ASSERT_NE(graph->Find("living room"), nullptr);
  EXPECT_EQ(graph->Find("living room")->kind, ConceptKind::kReference);

  set.environments[0].visual.pop_back();
  EXPECT_EQ(store->SaveReferenceSet(set, kAlice).status().code(), StatusCode::kInvalidArgument);
}

TEST_P(StoreMemoryTest, KeepsTheLatestCalibrationPerSpace) {
  auto store = OpenStore();
  EXPECT_EQ(store->LatestCalibrationReport("").status().code(), StatusCode::kNotFound);
  CalibrationRecord visual{0, "visual", "mobilenetv2", "scene15", 1500, 12.5, 10.25, "{}", "", ""};
  CalibrationRecord semantic = visual;
  semantic.space = "semantic";
  semantic.s_star = 0.75;
  ASSERT_TRUE(store->SaveCalibrationReport(visual, kAlice).ok());
  ASSERT_TRUE(store->SaveCalibrationReport(semantic, kAlice).ok());
  EXPECT_EQ(store->LatestCalibrationReport("visual")->s_star, 12.5);
  EXPECT_EQ(store->LatestCalibrationReport("")->space, "semantic");
  visual.report_json = "not json";
  EXPECT_EQ(store->SaveCalibrationReport(visual, kAlice).status().code(),
            StatusCode::kInvalidArgument);
}

TEST_P(StoreMemoryTest, ReadersSeeCommittedStateWhileWritersRun) {
  auto store = OpenStore();
  std::atomic<bool> failed{false};
  std::thread writer([&] {
    for (int i = 0; i < 20; ++i) {
      ExperienceDraft d;
      d.embedding = {float(i)};
      if (!store->AddExperience(d, kRobot).ok()) failed = true;
    }
  });
  size_t last = 0;
  for (int i = 0; i < 50; ++i) {
    auto memory = store->ListExperiences("");
    ASSERT_TRUE(memory.ok()) << memory.status().ToString();
    EXPECT_GE(memory->size(), last);  // committed rows never disappear
    last = memory->size();
  }
  writer.join();
  EXPECT_FALSE(failed);
  EXPECT_EQ(store->ListExperiences("")->size(), 20u);
  EXPECT_TRUE(store->VerifyAudit()->ok);
}

KENNING_STORE_TESTS(StoreMemoryTest);

}  // namespace
}  // namespace kenning::ontology
