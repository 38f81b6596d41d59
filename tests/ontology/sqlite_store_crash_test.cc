// Kills a writing child process with SIGKILL at random moments and checks
// that every write it had acknowledged survived, with an intact database
// and audit chain.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <random>
#include <thread>

#include "ontology/sqlite_store.h"
#include "tests/ontology/raw_db.h"
#include "tests/ontology/temp_dir.h"

namespace kenning::ontology {
namespace {

// One acknowledgement, written to the pipe only after the commit returned.
struct Ack {
  char kind;  // 'P': prompt `value` answered; 'S': statement at version `value`
  int64_t value;
};

constexpr int kKills = 60;

// The child: answers fresh prompts and edits one statement until killed.
[[noreturn]] void WriteUntilKilled(const std::filesystem::path& dir, int64_t statement_id, int fd) {
  auto store = SqliteStore::OpenDataDir(dir);
  if (!store.ok()) _exit(2);
  auto current = (*store)->GetStatement(statement_id);
  if (!current.ok()) _exit(3);
  int64_t version = current->version;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  const Actor robot{"robot-1", "robot"};
  const Actor expert{"alice", "expert"};
  for (int i = 0; std::chrono::steady_clock::now() < deadline; ++i) {
    PromptDraft draft;
    draft.robot = "robot-1";
    draft.session = "crash";
    draft.embedding = {static_cast<float>(i), 1.0f, 2.0f};
    auto prompt = (*store)->CreatePrompt(draft, robot);
    if (!prompt.ok()) _exit(4);
    if (!(*store)->AnswerPrompt(prompt->id, {i % 2 == 0, "ok"}, expert).ok()) _exit(5);
    Ack ack{'P', prompt->id};
    if (write(fd, &ack, sizeof(ack)) != sizeof(ack)) _exit(6);

    StatementDraft edit;
    edit.concept_text = "nature " + std::to_string(i);
    auto updated = (*store)->UpdateStatement(statement_id, version, edit, expert);
    if (!updated.ok()) _exit(7);
    version = updated->version;
    ack = {'S', version};
    if (write(fd, &ack, sizeof(ack)) != sizeof(ack)) _exit(6);
  }
  _exit(0);
}

TEST(SqliteStoreCrashTest, AcknowledgedWritesSurviveKill9) {
  TempDir dir;
  int64_t statement_id = 0;
  {
    auto store = OpenStore(dir.path());
    StatementDraft d;
    d.concept_text = "nature";
    auto s = store->CreateStatement(d, kAlice);
    ASSERT_TRUE(s.ok());
    statement_id = s->id;
  }
  std::mt19937 random(20240601);
  std::uniform_int_distribution<int> delay_us(0, 60000);
  int64_t acknowledged_prompts = 0;
  int64_t acknowledged_version = 1;
  for (int round = 0; round < kKills; ++round) {
    SCOPED_TRACE("kill " + std::to_string(round));
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(fds[0]);
      WriteUntilKilled(dir.path(), statement_id, fds[1]);
    }
    close(fds[1]);
    // Kill at a random moment after the child's first acknowledged write, so
    // the kill lands among commits rather than while the file is opened.
    std::vector<int64_t> prompts;
    Ack ack;
    ASSERT_EQ(read(fds[0], &ack, sizeof(ack)), static_cast<ssize_t>(sizeof(ack)));
    ASSERT_EQ(ack.kind, 'P');
    prompts.push_back(ack.value);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(random)));
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int wstatus = 0;
    ASSERT_EQ(waitpid(child, &wstatus, 0), child);
    // A child that exited by itself failed a write; SIGKILL is the expected end.
    ASSERT_TRUE(WIFSIGNALED(wstatus)) << "child exited with " << WEXITSTATUS(wstatus);

    while (read(fds[0], &ack, sizeof(ack)) == sizeof(ack)) {
      if (ack.kind == 'P') prompts.push_back(ack.value);
      if (ack.kind == 'S') acknowledged_version = std::max(acknowledged_version, ack.value);
    }
    close(fds[0]);
    acknowledged_prompts += static_cast<int64_t>(prompts.size());

    {
      RawDb raw(dir.path() / "kenning.db");
      ASSERT_EQ(raw.Text("PRAGMA integrity_check"), "ok");
    }
    auto store = OpenStore(dir.path());
    ASSERT_NE(store, nullptr);
    for (int64_t id : prompts) {
      auto prompt = store->GetPrompt(id);
      ASSERT_TRUE(prompt.ok()) << "acknowledged prompt " << id << " lost";
      ASSERT_EQ(prompt->status, PromptStatus::kAnswered);
      ASSERT_TRUE(prompt->experience_id.has_value());
    }
    auto statement = store->GetStatement(statement_id);
    ASSERT_TRUE(statement.ok());
    ASSERT_GE(statement->version, acknowledged_version);
    ASSERT_EQ(static_cast<int64_t>(store->StatementHistory(statement_id)->size()),
              statement->version);
    auto audit = store->VerifyAudit();
    ASSERT_TRUE(audit.ok());
    ASSERT_TRUE(audit->ok) << audit->message;
  }
  // Every answered prompt has exactly one memory entry.
  auto store = OpenStore(dir.path());
  int64_t answered = 0;
  auto all = store->ListPrompts({.status = PromptStatus::kAnswered, .limit = 1000000});
  ASSERT_TRUE(all.ok());
  for (const FeedbackPrompt& p : *all) {
    answered += p.experience_id.has_value();
  }
  EXPECT_EQ(static_cast<int64_t>(store->ListExperiences("")->size()), answered);
  EXPECT_GE(answered, acknowledged_prompts);
  RecordProperty("acknowledged_prompts", std::to_string(acknowledged_prompts));
  RecordProperty("statement_version", std::to_string(acknowledged_version));
  std::printf("crash test: %d kills, %lld acknowledged answers, statement at version >= %lld\n",
              kKills, static_cast<long long>(acknowledged_prompts),
              static_cast<long long>(acknowledged_version));
}

}  // namespace
}  // namespace kenning::ontology
