// Several store instances on one database, as several kenning processes
// (replicas) would open it, and a store reopened after it was closed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "ontology/clock.h"
#include "tests/ontology/store_backends.h"

namespace kenning::ontology {
namespace {

class StoreReplicasTest : public StoreTest {};

const Actor kRobot{"robot-1", "robot"};

// Two instances, two writer threads each: every write appends one audit row,
// so the trail must hold exactly one row per write, numbered 1..N without
// gaps, each linking to the one before it (a fork would be two rows after one
// head: a repeated seq or prev_hash, or a broken link).
TEST_P(StoreReplicasTest, ConcurrentWritersOfTwoInstancesMakeOneChain) {
  auto a = OpenStore();
  auto b = OpenStore();
  ASSERT_TRUE(a && b);
  constexpr int kThreads = 4, kWrites = 20;
  std::atomic<int> failures{0};
  std::string first_failure;
  std::mutex failure_mutex;
  auto fail = [&](const Status& status) {
    if (failures++ == 0) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      first_failure = status.ToString();
    }
  };
  std::vector<std::thread> writers;
  for (int t = 0; t < kThreads; ++t) {
    Store* store = t % 2 == 0 ? a.get() : b.get();
    writers.emplace_back([store, t, &fail] {
      for (int i = 0; i < kWrites; ++i) {
        if (i % 2 == 0) {
          AuditEntry e{"robot-" + std::to_string(t), "robot", "assess", "robot", std::to_string(i)};
          if (auto seq = store->AppendAudit(e); !seq.ok()) fail(seq.status());
        } else {
          StatementDraft d;
          d.concept_text = "forest " + std::to_string(t) + "-" + std::to_string(i);
          if (auto s = store->CreateStatement(d, kAlice); !s.ok()) fail(s.status());
        }
      }
    });
  }
  for (std::thread& w : writers) w.join();
  ASSERT_EQ(failures, 0) << first_failure;

  const int64_t total = kThreads * kWrites;
  auto verified = OpenStore()->VerifyAudit();
  ASSERT_TRUE(verified.ok()) << verified.status().ToString();
  EXPECT_TRUE(verified->ok) << verified->message;
  EXPECT_EQ(verified->rows, total);
  std::vector<AuditRecord> rows;
  ASSERT_TRUE(
      b->QueryAudit({}, [&](const AuditRecord& r) { return rows.push_back(r), true; }).ok());
  ASSERT_EQ(rows.size(), static_cast<size_t>(total));
  int statements = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].seq, static_cast<int64_t>(i) + 1);
    if (i > 0) {
      EXPECT_EQ(rows[i].prev_hash, rows[i - 1].hash) << "row " << rows[i].seq;
    }
    statements += rows[i].action == "statement.create";
  }
  EXPECT_EQ(statements, total / 2);
  EXPECT_EQ(a->ListStatements({})->size(), static_cast<size_t>(total / 2));
}

// The same with two processes (each its own store, as two kenning replicas),
// appending at once.
TEST_P(StoreReplicasTest, WritersInTwoProcessesMakeOneChain) {
  ASSERT_NE(OpenStore(), nullptr);  // migrated before the children start
  constexpr int kProcesses = 2, kWrites = 25;
  std::vector<pid_t> children;
  for (int p = 0; p < kProcesses; ++p) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      auto store = TryOpenStore();
      if (!store.ok()) _exit(2);
      for (int i = 0; i < kWrites; ++i) {
        AuditEntry e{"replica-" + std::to_string(p), "robot", "assess", "robot", std::to_string(i)};
        if (!(*store)->AppendAudit(e).ok()) _exit(3);
      }
      _exit(0);
    }
    children.push_back(child);
  }
  for (pid_t child : children) {
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  }
  auto store = OpenStore();
  auto verified = store->VerifyAudit();
  ASSERT_TRUE(verified.ok()) << verified.status().ToString();
  EXPECT_TRUE(verified->ok) << verified->message;
  EXPECT_EQ(verified->rows, kProcesses * kWrites);
  std::vector<int> per_replica(kProcesses);
  ASSERT_TRUE(store
                  ->QueryAudit({},
                               [&](const AuditRecord& r) {
                                 ++per_replica[r.actor == "replica-1"];
                                 return true;
                               })
                  .ok());
  EXPECT_EQ(per_replica, (std::vector<int>{kWrites, kWrites}));
}

TEST_P(StoreReplicasTest, AStaleVersionFromAnotherInstanceIsConflict) {
  auto a = OpenStore();
  auto b = OpenStore();
  StatementDraft d;
  d.concept_text = "nature";
  auto created = a->CreateStatement(d, kAlice);
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  ASSERT_EQ(b->GetStatement(created->id)->version, 1);  // Bob reads version 1
  d.concept_text = "forests";
  ASSERT_TRUE(a->UpdateStatement(created->id, 1, d, kAlice).ok());
  d.concept_text = "lakes";
  auto stale = b->UpdateStatement(created->id, 1, d, kBob);
  EXPECT_EQ(stale.status().code(), StatusCode::kConflict) << stale.status().ToString();
  EXPECT_NE(stale.status().message().find("version 2, not 1"), std::string::npos);
  EXPECT_EQ(b->GetStatement(created->id)->concept_text, "forests");

  auto skill = a->GetSkill("default");
  ASSERT_TRUE(skill.ok());
  SkillSettings settings;
  ASSERT_TRUE(a->UpdateSkillSettings("default", skill->version, settings, kAlice).ok());
  EXPECT_EQ(b->UpdateSkillSettings("default", skill->version, settings, kBob).status().code(),
            StatusCode::kConflict);
  EXPECT_EQ(b->GetSkill("default")->version, skill->version + 1);
}

// What one instance wrote, a new instance on the same location reads, after
// the first is gone (a restart).
TEST_P(StoreReplicasTest, ReopeningKeepsEverything) {
  int64_t now = *ParseUtcMillis("2025-02-03T04:05:06.789Z");
  auto store = OpenStore([&] { return now; });
  StatementDraft d;
  d.concept_text = "nature";
  d.weight = 0.1 + 0.2;  // not a short decimal: must come back bit for bit
  auto statement = store->CreateStatement(d, kAlice);
  ASSERT_TRUE(statement.ok()) << statement.status().ToString();
  d.concept_text = "forests";
  ASSERT_TRUE(store->UpdateStatement(statement->id, 1, d, kBob).ok());
  auto forest = store->CreateConcept({"forest", "", {"woods"}}, kAlice);
  auto nature = store->CreateConcept({"nature", "", {}}, kAlice);
  ASSERT_TRUE(forest.ok() && nature.ok());
  ASSERT_TRUE(store->AddRelation({forest->id, nature->id, RelationType::kIsA, 0.75}, kAlice).ok());
  auto token = store->CreateToken("robot-1", Role::kRobot, "", kAlice);
  ASSERT_TRUE(token.ok());
  PromptDraft p;
  p.robot = "robot-1";
  p.embedding = {0.5f, -1.25f};
  p.embedder = "toy";
  p.thumbnail_jpeg = std::string("\xFF\xD8\x00\x01", 4);
  p.p_known = 0.3;
  auto prompt = store->CreatePrompt(p, kRobot);
  ASSERT_TRUE(prompt.ok()) << prompt.status().ToString();
  ASSERT_TRUE(store->AnswerPrompt(prompt->id, {true, "fine"}, kAlice).ok());
  // 1 statement + 1 edit + 2 concepts + 1 relation + 1 token + 1 prompt + 1 answer.
  constexpr int64_t kAuditRows = 8;
  auto knowledge = store->ExportKnowledge();
  ASSERT_TRUE(knowledge.ok());
  store.reset();

  auto reopened = OpenStore();
  ASSERT_NE(reopened, nullptr);
  auto again = reopened->GetStatement(statement->id);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->version, 2);
  EXPECT_EQ(again->concept_text, "forests");
  EXPECT_EQ(again->updated_by, "bob");
  EXPECT_EQ(again->created_at, "2025-02-03T04:05:06.789Z");
  EXPECT_EQ(again->weight, 0.1 + 0.2);
  EXPECT_EQ(reopened->StatementHistory(statement->id)->size(), 2u);
  auto graph = reopened->LoadGraph();
  ASSERT_TRUE(graph.ok());
  ASSERT_NE(graph->Find("woods"), nullptr);
  EXPECT_EQ(graph->Find("woods")->id, forest->id);
  auto reexported = reopened->ExportKnowledge();
  ASSERT_TRUE(reexported.ok());
  EXPECT_EQ(reexported->concepts, knowledge->concepts);
  EXPECT_EQ(reexported->relations, knowledge->relations);
  EXPECT_EQ(reexported->statements, knowledge->statements);
  ASSERT_EQ(reexported->relations.size(), 1u);
  EXPECT_EQ(reexported->relations[0].weight, 0.75);
  EXPECT_TRUE(reopened->VerifyToken(token->plaintext).ok());
  auto answered = reopened->GetPrompt(prompt->id);
  ASSERT_TRUE(answered.ok());
  EXPECT_EQ(answered->status, PromptStatus::kAnswered);
  EXPECT_EQ(answered->comment, "fine");
  EXPECT_EQ(answered->thumbnail_jpeg, std::string("\xFF\xD8\x00\x01", 4));
  EXPECT_EQ(answered->embedding, (std::vector<float>{0.5f, -1.25f}));
  EXPECT_EQ(answered->p_known, 0.3);
  auto memory = reopened->ListExperiences("");
  ASSERT_EQ(memory->size(), 1u);
  EXPECT_EQ((*memory)[0].embedding, (std::vector<float>{0.5f, -1.25f}));
  EXPECT_TRUE((*memory)[0].competent);
  auto verified = reopened->VerifyAudit();
  ASSERT_TRUE(verified.ok());
  EXPECT_TRUE(verified->ok) << verified->message;
  EXPECT_EQ(verified->rows, kAuditRows);
  // New rows get new ids after a restart, after the ones already there.
  auto third = reopened->CreateConcept({"lake", "", {}}, kAlice);
  ASSERT_TRUE(third.ok()) << third.status().ToString();
  EXPECT_GT(third->id, nature->id);
}

// The change log another replica reads: each instance sees the other's
// writes in commit order (seq 1: B's statement, 2: B's assessment, 3: A's
// statement), never its own, never an assessment, and pages through them.
TEST_P(StoreReplicasTest, ChangesAfterShowsTheOtherInstancesWrites) {
  auto a = OpenStore();
  auto b = OpenStore();
  ASSERT_TRUE(a && b);
  ASSERT_EQ(*a->AuditHeadSeq(), 0);  // following from the start
  ASSERT_EQ(*b->AuditHeadSeq(), 0);
  StatementDraft d;
  d.concept_text = "forest";
  auto by_b = b->CreateStatement(d, kAlice);
  ASSERT_TRUE(by_b.ok()) << by_b.status().ToString();
  ASSERT_TRUE(b->AppendAudit({"robot-1", "robot", "assess", "robot", "robot-1"}).ok());
  d.concept_text = "kitchen";
  auto by_a = a->CreateStatement(d, kAlice);
  ASSERT_TRUE(by_a.ok()) << by_a.status().ToString();

  auto seen_by_a = a->ChangesAfter(0, 100);
  ASSERT_TRUE(seen_by_a.ok()) << seen_by_a.status().ToString();
  ASSERT_EQ(seen_by_a->changes.size(), 1u);
  EXPECT_EQ(seen_by_a->changes[0].seq, 1);
  EXPECT_EQ(seen_by_a->changes[0].action, "statement.create");
  EXPECT_EQ(seen_by_a->changes[0].entity, "statement");
  EXPECT_EQ(seen_by_a->changes[0].entity_id, std::to_string(by_b->id));
  EXPECT_EQ(seen_by_a->last_seq, 3);
  EXPECT_FALSE(seen_by_a->more);

  auto seen_by_b = b->ChangesAfter(0, 100);
  ASSERT_TRUE(seen_by_b.ok());
  ASSERT_EQ(seen_by_b->changes.size(), 1u);
  EXPECT_EQ(seen_by_b->changes[0].seq, 3);
  EXPECT_EQ(seen_by_b->changes[0].entity_id, std::to_string(by_a->id));
  EXPECT_EQ(seen_by_b->last_seq, 3);
  EXPECT_TRUE(a->ChangesAfter(3, 100)->changes.empty());

  // An instance that wrote nothing sees both, a page of one row at a time.
  auto c = OpenStore();
  auto first = c->ChangesAfter(0, 1);
  ASSERT_TRUE(first.ok());
  ASSERT_EQ(first->changes.size(), 1u);
  EXPECT_EQ(first->changes[0].seq, 1);
  EXPECT_EQ(first->last_seq, 1);
  EXPECT_TRUE(first->more);
  auto second = c->ChangesAfter(first->last_seq, 1);
  ASSERT_EQ(second->changes.size(), 1u);
  EXPECT_EQ(second->changes[0].seq, 3);
  auto third = c->ChangesAfter(second->last_seq, 1);
  EXPECT_TRUE(third->changes.empty());
  EXPECT_EQ(third->last_seq, 3);
  EXPECT_FALSE(third->more);
}

KENNING_STORE_TESTS(StoreReplicasTest);

}  // namespace
}  // namespace kenning::ontology
