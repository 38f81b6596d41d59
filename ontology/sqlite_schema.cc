#include "ontology/sqlite_schema.h"

#include <string>

namespace kenning::ontology {
namespace {

// Version 0 -> 1.
constexpr std::string_view kV1 = R"sql(
CREATE TABLE skills (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE COLLATE NOCASE,
  description TEXT NOT NULL DEFAULT '',
  created_by TEXT NOT NULL,
  created_at TEXT NOT NULL);
INSERT INTO skills (name, description, created_by, created_at)
  VALUES ('default', 'the task of the robot''s AI when none is named', 'kenning',
          strftime('%Y-%m-%dT%H:%M:%fZ', 'now'));
CREATE TABLE concepts (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE COLLATE NOCASE,
  phrase TEXT NOT NULL,
  created_by TEXT NOT NULL,
  created_at TEXT NOT NULL);
CREATE TABLE concept_aliases (
  concept_id INTEGER NOT NULL REFERENCES concepts(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  alias TEXT NOT NULL,
  PRIMARY KEY (concept_id, position));
CREATE TABLE relations (
  id INTEGER PRIMARY KEY,
  from_id INTEGER NOT NULL REFERENCES concepts(id),
  to_id INTEGER NOT NULL REFERENCES concepts(id),
  type TEXT NOT NULL CHECK (type IN ('is_a', 'related_to')),
  weight REAL,
  author TEXT NOT NULL,
  created_at TEXT NOT NULL,
  UNIQUE (from_id, to_id, type));
CREATE TABLE statements (
  id INTEGER PRIMARY KEY,
  polarity TEXT NOT NULL CHECK (polarity IN ('competent', 'not_competent')),
  concept_text TEXT NOT NULL,
  skill TEXT NOT NULL,
  weight REAL,
  note TEXT NOT NULL DEFAULT '',
  source_text TEXT NOT NULL DEFAULT '',
  author TEXT NOT NULL,
  updated_by TEXT NOT NULL,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL,
  version INTEGER NOT NULL,
  deleted INTEGER NOT NULL DEFAULT 0);
CREATE INDEX statements_skill ON statements (skill, deleted);
CREATE TABLE statement_history (
  statement_id INTEGER NOT NULL,
  version INTEGER NOT NULL,
  change TEXT NOT NULL,
  polarity TEXT NOT NULL,
  concept_text TEXT NOT NULL,
  skill TEXT NOT NULL,
  weight REAL,
  note TEXT NOT NULL,
  source_text TEXT NOT NULL,
  deleted INTEGER NOT NULL,
  changed_by TEXT NOT NULL,
  changed_at TEXT NOT NULL,
  PRIMARY KEY (statement_id, version));
CREATE TABLE api_tokens (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  role TEXT NOT NULL CHECK (role IN ('robot', 'expert', 'auditor', 'admin')),
  token_sha256 TEXT NOT NULL UNIQUE,
  created_by TEXT NOT NULL,
  created_at TEXT NOT NULL,
  expires_at TEXT,
  revoked_at TEXT);
CREATE TABLE audit_log (
  seq INTEGER PRIMARY KEY,
  time TEXT NOT NULL,
  actor TEXT NOT NULL,
  role TEXT NOT NULL,
  action TEXT NOT NULL,
  entity TEXT NOT NULL,
  entity_id TEXT NOT NULL,
  outcome TEXT NOT NULL,
  details TEXT NOT NULL,
  prev_hash TEXT NOT NULL,
  hash TEXT NOT NULL);
CREATE INDEX audit_time ON audit_log (time);
CREATE INDEX audit_actor ON audit_log (actor, seq);
CREATE INDEX audit_action ON audit_log (action, seq);
CREATE INDEX audit_entity ON audit_log (entity, entity_id, seq);
CREATE TABLE audit_head (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  rows INTEGER NOT NULL,
  hash TEXT NOT NULL);
INSERT INTO audit_head VALUES
  (1, 0, '0000000000000000000000000000000000000000000000000000000000000000');
CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
  BEGIN SELECT RAISE(ABORT, 'the audit trail is append-only'); END;
CREATE TRIGGER audit_log_no_delete BEFORE DELETE ON audit_log
  BEGIN SELECT RAISE(ABORT, 'the audit trail is append-only'); END;
CREATE TRIGGER audit_head_no_delete BEFORE DELETE ON audit_head
  BEGIN SELECT RAISE(ABORT, 'the audit head cannot be deleted'); END;
)sql";

// Version 1 -> 2. Embeddings are float32 BLOBs in the machine's (little-endian)
// byte order, with their dimension and the embedder that made them.
constexpr std::string_view kV2 = R"sql(
ALTER TABLE concepts ADD COLUMN kind TEXT NOT NULL DEFAULT 'environment'
  CHECK (kind IN ('environment', 'reference'));
CREATE TABLE memory_experiences (
  id INTEGER PRIMARY KEY,
  skill TEXT NOT NULL,
  dim INTEGER NOT NULL,
  embedder TEXT NOT NULL,
  embedding BLOB NOT NULL,
  competent INTEGER NOT NULL,
  source TEXT NOT NULL CHECK (source IN ('human', 'propagated', 'imported')),
  prompt_id INTEGER,
  batch TEXT NOT NULL DEFAULT '',
  robot TEXT NOT NULL,
  session TEXT NOT NULL,
  created_by TEXT NOT NULL,
  created_at TEXT NOT NULL,
  retracted_at TEXT);
CREATE INDEX memory_skill ON memory_experiences (skill, retracted_at);
CREATE INDEX memory_batch ON memory_experiences (batch);
CREATE TABLE observations (
  id INTEGER PRIMARY KEY,
  robot TEXT NOT NULL,
  session TEXT NOT NULL,
  skill TEXT NOT NULL,
  dim INTEGER NOT NULL,
  embedder TEXT NOT NULL,
  embedding BLOB NOT NULL,
  assessment_id TEXT NOT NULL,
  observed_at TEXT NOT NULL);
CREATE INDEX observations_session ON observations (robot, session, skill);
CREATE TABLE feedback_prompts (
  id INTEGER PRIMARY KEY,
  status TEXT NOT NULL CHECK (status IN ('pending', 'answered')),
  robot TEXT NOT NULL,
  skill TEXT NOT NULL,
  session TEXT NOT NULL,
  thumbnail_jpeg BLOB,
  dim INTEGER NOT NULL,
  embedder TEXT NOT NULL,
  embedding BLOB NOT NULL,
  p_known REAL NOT NULL,
  context TEXT NOT NULL,
  answer INTEGER,
  comment TEXT NOT NULL DEFAULT '',
  answered_by TEXT NOT NULL DEFAULT '',
  answered_at TEXT NOT NULL DEFAULT '',
  experience_id INTEGER,
  created_at TEXT NOT NULL);
CREATE INDEX prompts_status ON feedback_prompts (status, robot, id);
CREATE TABLE reference_sets (
  id INTEGER PRIMARY KEY,
  dataset TEXT NOT NULL,
  visual_embedder TEXT NOT NULL,
  semantic_embedder TEXT NOT NULL,
  visual_dim INTEGER NOT NULL,
  semantic_dim INTEGER NOT NULL,
  created_by TEXT NOT NULL,
  created_at TEXT NOT NULL);
CREATE TABLE reference_environments (
  id INTEGER PRIMARY KEY,
  set_id INTEGER NOT NULL REFERENCES reference_sets(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  phrase TEXT NOT NULL,
  image_count INTEGER NOT NULL,
  visual BLOB NOT NULL,
  semantic BLOB NOT NULL,
  image_ids TEXT NOT NULL DEFAULT '[]',
  UNIQUE (set_id, position));
CREATE TABLE calibration_reports (
  id INTEGER PRIMARY KEY,
  space TEXT NOT NULL,
  embedder TEXT NOT NULL,
  dataset TEXT NOT NULL,
  n INTEGER NOT NULL,
  s_star REAL NOT NULL,
  mean_distance REAL NOT NULL,
  report TEXT NOT NULL,
  created_by TEXT NOT NULL,
  created_at TEXT NOT NULL);
)sql";

// Version 2 -> 3. An observation names the prompt it joined, so that an
// answer labels that prompt's frames only; rows from version 2 keep NULL.
constexpr std::string_view kV3 = R"sql(
ALTER TABLE observations ADD COLUMN prompt_id INTEGER REFERENCES feedback_prompts(id);
CREATE INDEX observations_prompt ON observations (prompt_id);
)sql";

// Version 3 -> 4. A skill's own settings (ontology/skill.h SkillSettings) as
// the JSON object ToJson(SkillSettings) writes, and their version.
constexpr std::string_view kV4 = R"sql(
ALTER TABLE skills ADD COLUMN settings TEXT NOT NULL DEFAULT '{}';
ALTER TABLE skills ADD COLUMN version INTEGER NOT NULL DEFAULT 1;
)sql";

}  // namespace

const std::vector<std::string_view>& SchemaMigrations() {
  static const std::vector<std::string_view> kSteps = {kV1, kV2, kV3, kV4};
  static_assert(kSchemaVersion == 4, "add the migration step for the new version");
  return kSteps;
}

Status MigrateSchema(SqliteConnection& db) {
  KENNING_ASSIGN_OR_RETURN(int64_t version, db.QueryInt("PRAGMA user_version"));
  const auto& steps = SchemaMigrations();
  if (version > static_cast<int64_t>(steps.size())) {
    return FailedPreconditionError("the database has schema version " + std::to_string(version) +
                                   " but this kenning knows only up to " +
                                   std::to_string(steps.size()) + "; upgrade kenning");
  }
  for (size_t step = static_cast<size_t>(version); step < steps.size(); ++step) {
    KENNING_RETURN_IF_ERROR(db.Exec("BEGIN IMMEDIATE"));
    Status status = db.Exec(steps[step]);
    if (status.ok()) status = db.Exec("PRAGMA user_version = " + std::to_string(step + 1));
    if (status.ok()) status = db.Exec("COMMIT");
    if (!status.ok()) {
      (void)db.Exec("ROLLBACK");
      return status.WithContext("migrating the schema to version " + std::to_string(step + 1));
    }
  }
  return Status::Ok();
}

}  // namespace kenning::ontology
