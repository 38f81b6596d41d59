#include "ontology/sqlite_schema.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "ontology/audit_chain.h"
#include "ontology/sqlite_store.h"
#include "tests/ontology/raw_db.h"
#include "tests/ontology/temp_dir.h"

namespace kenning::ontology {
namespace {

// The version-1 schema as released, written out here independently of the
// migration code, so a change to a released step is caught.
constexpr char kV1Ddl[] = R"sql(
CREATE TABLE skills (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE COLLATE NOCASE,
  description TEXT NOT NULL DEFAULT '', created_by TEXT NOT NULL, created_at TEXT NOT NULL);
INSERT INTO skills (name, description, created_by, created_at)
  VALUES ('default', 'the task of the robot''s AI when none is named', 'kenning',
          '2024-01-01T00:00:00.000Z');
CREATE TABLE concepts (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE COLLATE NOCASE,
  phrase TEXT NOT NULL, created_by TEXT NOT NULL, created_at TEXT NOT NULL);
CREATE TABLE concept_aliases (concept_id INTEGER NOT NULL REFERENCES concepts(id) ON DELETE CASCADE,
  position INTEGER NOT NULL, alias TEXT NOT NULL, PRIMARY KEY (concept_id, position));
CREATE TABLE relations (id INTEGER PRIMARY KEY, from_id INTEGER NOT NULL REFERENCES concepts(id),
  to_id INTEGER NOT NULL REFERENCES concepts(id),
  type TEXT NOT NULL CHECK (type IN ('is_a', 'related_to')), weight REAL, author TEXT NOT NULL,
  created_at TEXT NOT NULL, UNIQUE (from_id, to_id, type));
CREATE TABLE statements (id INTEGER PRIMARY KEY,
  polarity TEXT NOT NULL CHECK (polarity IN ('competent', 'not_competent')),
  concept_text TEXT NOT NULL, skill TEXT NOT NULL, weight REAL, note TEXT NOT NULL DEFAULT '',
  source_text TEXT NOT NULL DEFAULT '', author TEXT NOT NULL, updated_by TEXT NOT NULL,
  created_at TEXT NOT NULL, updated_at TEXT NOT NULL, version INTEGER NOT NULL,
  deleted INTEGER NOT NULL DEFAULT 0);
CREATE INDEX statements_skill ON statements (skill, deleted);
CREATE TABLE statement_history (statement_id INTEGER NOT NULL, version INTEGER NOT NULL,
  change TEXT NOT NULL, polarity TEXT NOT NULL, concept_text TEXT NOT NULL, skill TEXT NOT NULL,
  weight REAL, note TEXT NOT NULL, source_text TEXT NOT NULL, deleted INTEGER NOT NULL,
  changed_by TEXT NOT NULL, changed_at TEXT NOT NULL, PRIMARY KEY (statement_id, version));
CREATE TABLE api_tokens (id INTEGER PRIMARY KEY, name TEXT NOT NULL,
  role TEXT NOT NULL CHECK (role IN ('robot', 'expert', 'auditor', 'admin')),
  token_sha256 TEXT NOT NULL UNIQUE, created_by TEXT NOT NULL, created_at TEXT NOT NULL,
  expires_at TEXT, revoked_at TEXT);
CREATE TABLE audit_log (seq INTEGER PRIMARY KEY, time TEXT NOT NULL, actor TEXT NOT NULL,
  role TEXT NOT NULL, action TEXT NOT NULL, entity TEXT NOT NULL, entity_id TEXT NOT NULL,
  outcome TEXT NOT NULL, details TEXT NOT NULL, prev_hash TEXT NOT NULL, hash TEXT NOT NULL);
CREATE INDEX audit_time ON audit_log (time);
CREATE INDEX audit_actor ON audit_log (actor, seq);
CREATE INDEX audit_action ON audit_log (action, seq);
CREATE INDEX audit_entity ON audit_log (entity, entity_id, seq);
CREATE TABLE audit_head (id INTEGER PRIMARY KEY CHECK (id = 1), rows INTEGER NOT NULL,
  hash TEXT NOT NULL);
INSERT INTO audit_head VALUES
  (1, 0, '0000000000000000000000000000000000000000000000000000000000000000');
CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
  BEGIN SELECT RAISE(ABORT, 'the audit trail is append-only'); END;
CREATE TRIGGER audit_log_no_delete BEFORE DELETE ON audit_log
  BEGIN SELECT RAISE(ABORT, 'the audit trail is append-only'); END;
CREATE TRIGGER audit_head_no_delete BEFORE DELETE ON audit_head
  BEGIN SELECT RAISE(ABORT, 'the audit head cannot be deleted'); END;
PRAGMA user_version = 1;
)sql";

// A version-1 database with one of everything, audit chain included.
void WriteV1Database(const std::filesystem::path& path) {
  RawDb db(path);
  db.Exec(kV1Ddl);
  db.Exec(
      "INSERT INTO concepts VALUES (1, 'nature', 'nature', 'alice', '2024-01-02T00:00:00.000Z');"
      "INSERT INTO concepts VALUES (2, 'forest', 'forest', 'alice', '2024-01-02T00:00:01.000Z');"
      "INSERT INTO concept_aliases VALUES (2, 0, 'woods');"
      "INSERT INTO relations VALUES (7, 2, 1, 'is_a', 0.9, 'bob', '2024-01-02T00:00:02.000Z');"
      "INSERT INTO statements VALUES (3, 'not_competent', 'nature', 'default', NULL, 'n', '', "
      "'alice', 'alice', '2024-01-03T00:00:00.000Z', '2024-01-03T00:00:00.000Z', 1, 0);"
      "INSERT INTO statement_history VALUES (3, 1, 'create', 'not_competent', 'nature', "
      "'default', NULL, 'n', '', 0, 'alice', '2024-01-03T00:00:00.000Z');");
  std::string prev(kGenesisHash);
  for (int seq = 1; seq <= 3; ++seq) {
    AuditRecord r{seq,
                  "2024-01-03T00:00:0" + std::to_string(seq) + ".000Z",
                  "alice",
                  "expert",
                  "statement.create",
                  "statement",
                  "3",
                  "ok",
                  "{}",
                  prev,
                  ""};
    r.hash = AuditRowHash(prev, r);
    db.Exec("INSERT INTO audit_log VALUES (" + std::to_string(seq) + ", '" + r.time +
            "', 'alice', 'expert', 'statement.create', 'statement', '3', 'ok', '{}', '" + prev +
            "', '" + r.hash + "')");
    prev = r.hash;
  }
  db.Exec("UPDATE audit_head SET rows = 3, hash = '" + prev + "'");
}

TEST(SqliteSchemaTest, MigratesVersionOneKeepingData) {
  TempDir dir;
  WriteV1Database(dir.path() / "kenning.db");
  auto store = OpenStore(dir.path());
  ASSERT_NE(store, nullptr);

  auto graph = store->LoadGraph();
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  ASSERT_EQ(graph->concepts().size(), 2u);
  const Concept* forest = graph->Find("woods");
  ASSERT_NE(forest, nullptr);
  EXPECT_EQ(forest->id, 2);
  EXPECT_EQ(forest->kind, ConceptKind::kEnvironment);  // the column version 2 added
  ASSERT_EQ(graph->relations().size(), 1u);
  EXPECT_EQ(graph->relations()[0].author, "bob");
  EXPECT_EQ(graph->relations()[0].weight, 0.9);
  auto statement = store->GetStatement(3);
  ASSERT_TRUE(statement.ok());
  EXPECT_EQ(statement->note, "n");
  EXPECT_EQ(statement->created_at, "2024-01-03T00:00:00.000Z");

  auto verification = store->VerifyAudit();
  ASSERT_TRUE(verification.ok());
  EXPECT_TRUE(verification->ok) << verification->message;
  EXPECT_EQ(verification->rows, 3);

  // Version 4's skill settings: none set, version 1.
  auto skill = store->GetSkill("default");
  ASSERT_TRUE(skill.ok()) << skill.status().ToString();
  EXPECT_EQ(skill->version, 1);
  EXPECT_EQ(skill->settings, SkillSettings{});

  // Version-2 tables work, and the chain continues from the old head.
  PromptDraft prompt;
  prompt.embedding = {1.0f, 2.0f};
  ASSERT_TRUE(store->CreatePrompt(prompt, {"robot-1", "robot"}).ok());
  EXPECT_EQ(store->VerifyAudit()->rows, 4);
  EXPECT_TRUE(store->VerifyAudit()->ok);
  store.reset();

  RawDb raw(dir.path() / "kenning.db");
  EXPECT_EQ(raw.Text("PRAGMA user_version"), std::to_string(kSchemaVersion));
  TempDir fresh_dir;
  ASSERT_NE(OpenStore(fresh_dir.path()), nullptr);
  RawDb fresh(fresh_dir.path() / "kenning.db");
  EXPECT_EQ(raw.Columns(), fresh.Columns());
}

TEST(SqliteSchemaTest, CreatesCurrentSchemaFromEmptyFile) {
  TempDir dir;
  ASSERT_NE(OpenStore(dir.path()), nullptr);
  RawDb raw(dir.path() / "kenning.db");
  EXPECT_EQ(raw.Text("PRAGMA user_version"), "4");
  EXPECT_EQ(raw.Text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw.Text("SELECT name FROM skills WHERE id = 1"), "default");
  EXPECT_EQ(raw.Text("SELECT count(*) FROM sqlite_master WHERE name = 'feedback_prompts'"), "1");
  EXPECT_EQ(SchemaMigrations().size(), static_cast<size_t>(kSchemaVersion));
}

TEST(SqliteSchemaTest, ReopeningDoesNotMigrateAgain) {
  TempDir dir;
  {
    auto store = OpenStore(dir.path());
    ASSERT_TRUE(store->CreateConcept({"forest", "", {}, ConceptKind::kEnvironment}, kAlice).ok());
  }
  auto store = OpenStore(dir.path());
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->LoadGraph()->concepts().size(), 1u);
}

TEST(SqliteSchemaTest, RefusesNewerDatabase) {
  TempDir dir;
  {
    RawDb raw(dir.path() / "kenning.db");
    raw.Exec("PRAGMA user_version = 99");
  }
  auto store = SqliteStore::OpenDataDir(dir.path());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("upgrade kenning"), std::string::npos);
}

TEST(SqliteSchemaTest, ReportsAFileThatIsNotADatabase) {
  TempDir dir;
  {
    std::FILE* f = std::fopen((dir.path() / "kenning.db").c_str(), "wb");
    std::fputs("this is not an SQLite database, just text that is long enough to have a header", f);
    std::fclose(f);
  }
  auto store = SqliteStore::OpenDataDir(dir.path());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss) << store.status().ToString();
}

}  // namespace
}  // namespace kenning::ontology
