#ifndef KENNING_ONTOLOGY_SQLITE_STORE_H_
#define KENNING_ONTOLOGY_SQLITE_STORE_H_

#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ontology/clock.h"
#include "ontology/sqlite_connection.h"
#include "ontology/store.h"

namespace kenning::ontology {

struct SqliteStoreOptions {
  Clock clock = NowUnixMillis;  //!< time source for every stored time; must be thread-safe
  int busy_timeout_ms = 5000;   //!< wait for another process's lock this long
  size_t max_idle_readers = 8;  //!< reader connections kept open between calls
  //! The registered sqlite3_vfs every connection opens through (empty: the
  //! default); tests register one that injects I/O errors.
  std::string vfs;
};

//! The embedded store: one SQLite file in WAL mode with synchronous=FULL (a
//! commit that returned is on disk). One writer connection serialised by a
//! mutex, every write in BEGIN IMMEDIATE; readers use their own connections
//! from a pool and see the last committed state without waiting. Conflicts
//! (stale versions, answering an answered prompt) are audited with outcome
//! "conflict" in a transaction of their own. Thread-safe.
class SqliteStore final : public Store {
 public:
  //! Opens or creates the database file and migrates it to kSchemaVersion.
  static StatusOr<std::unique_ptr<SqliteStore>> Open(const std::filesystem::path& file,
                                                     SqliteStoreOptions options = {});
  //! Opens DIR/kenning.db, creating DIR when missing.
  static StatusOr<std::unique_ptr<SqliteStore>> OpenDataDir(const std::filesystem::path& dir,
                                                            SqliteStoreOptions options = {});
  //! Like OpenDataDir, but NotFound when DIR/kenning.db does not exist yet
  //! (for commands that only read or change an existing store).
  static StatusOr<std::unique_ptr<SqliteStore>> OpenExistingDataDir(
      const std::filesystem::path& dir, SqliteStoreOptions options = {});
  ~SqliteStore() override;

  const std::filesystem::path& path() const { return path_; }

  StatusOr<Skill> CreateSkill(const std::string& name, const std::string& description,
                              const Actor& actor) override;
  StatusOr<std::vector<Skill>> ListSkills() override;
  StatusOr<Skill> GetSkill(const std::string& name) override;
  StatusOr<Skill> UpdateSkillSettings(const std::string& name, int64_t expected_version,
                                      const SkillSettings& settings, const Actor& actor) override;

  StatusOr<Concept> CreateConcept(const ConceptDraft& draft, const Actor& actor) override;
  StatusOr<Concept> UpdateConcept(int64_t id, const ConceptDraft& draft,
                                  const Actor& actor) override;
  Status DeleteConcept(int64_t id, const Actor& actor) override;
  StatusOr<Relation> AddRelation(const RelationDraft& draft, const Actor& actor) override;
  Status DeleteRelation(int64_t id, const Actor& actor) override;
  StatusOr<MergeResult> MergeGraph(const std::vector<ConceptDraft>& concepts,
                                   const std::vector<NamedRelation>& relations,
                                   const Actor& actor) override;
  StatusOr<KnowledgeGraph> LoadGraph() override;

  StatusOr<CompetenceStatement> CreateStatement(const StatementDraft& draft,
                                                const Actor& actor) override;
  StatusOr<CompetenceStatement> GetStatement(int64_t id) override;
  StatusOr<std::vector<CompetenceStatement>> ListStatements(const StatementFilter& filter) override;
  StatusOr<CompetenceStatement> UpdateStatement(int64_t id, int64_t expected_version,
                                                const StatementDraft& draft,
                                                const Actor& actor) override;
  StatusOr<CompetenceStatement> DeleteStatement(int64_t id, int64_t expected_version,
                                                const Actor& actor) override;
  StatusOr<std::vector<CompetenceStatement>> StatementHistory(int64_t id) override;

  StatusOr<Knowledge> ExportKnowledge() override;
  Status ImportKnowledge(const Knowledge& knowledge, ImportMode mode, const Actor& actor) override;

  StatusOr<int64_t> AddExperience(const ExperienceDraft& draft, const Actor& actor) override;
  StatusOr<std::vector<int64_t>> AddExperiences(const std::vector<ExperienceDraft>& drafts,
                                                const Actor& actor) override;
  StatusOr<std::vector<MemoryExperience>> ListExperiences(const std::string& skill) override;
  StatusOr<int64_t> RetractBatch(const std::string& batch, const Actor& actor) override;

  StatusOr<int64_t> AddObservation(const ObservationDraft& draft, const Actor& actor) override;

  StatusOr<FeedbackPrompt> CreatePrompt(const PromptDraft& draft, const Actor& actor) override;
  StatusOr<FeedbackPrompt> GetPrompt(int64_t id) override;
  StatusOr<std::vector<FeedbackPrompt>> ListPrompts(const PromptFilter& filter) override;
  StatusOr<int64_t> CountPrompts(PromptStatus status) override;
  using Store::AnswerPrompt;
  StatusOr<AnsweredPrompt> AnswerPrompt(int64_t id, const PromptAnswer& answer,
                                        const PropagateAnswer& propagate,
                                        const Actor& actor) override;
  StatusOr<RetractedAnswer> RetractAnswer(int64_t id, const std::string& reason,
                                          const Actor& actor) override;

  StatusOr<NewToken> CreateToken(const std::string& name, Role role, const std::string& expires_at,
                                 const Actor& actor) override;
  StatusOr<ApiToken> VerifyToken(const std::string& plaintext) override;
  Status RevokeToken(int64_t id, const Actor& actor) override;
  StatusOr<std::vector<ApiToken>> ListTokens() override;

  StatusOr<int64_t> SaveReferenceSet(const ReferenceSetRecord& set, const Actor& actor) override;
  StatusOr<ReferenceSetRecord> LoadReferenceSet() override;
  StatusOr<int64_t> SaveCalibrationReport(const CalibrationRecord& report,
                                          const Actor& actor) override;
  StatusOr<CalibrationRecord> LatestCalibrationReport(const std::string& space) override;

  StatusOr<int64_t> AppendAudit(const AuditEntry& entry) override;
  StatusOr<std::vector<int64_t>> AppendAudits(const std::vector<AuditEntry>& entries) override;
  Status QueryAudit(const AuditFilter& filter,
                    const std::function<bool(const AuditRecord&)>& sink) override;
  StatusOr<AuditVerification> VerifyAudit() override;

 private:
  using Body = std::function<Status(SqliteConnection&)>;

  SqliteStore(std::filesystem::path path, SqliteStoreOptions options,
              std::unique_ptr<SqliteConnection> writer);

  std::string Now() const;
  //! Runs `body` inside BEGIN IMMEDIATE ... COMMIT on the writer connection.
  //! When it fails with Conflict, `failure` (if given an action) is audited
  //! with outcome "conflict" and the error message in its details.
  Status Write(const Body& body, const AuditEntry* failure = nullptr);
  //! Runs `body` in a read transaction (one snapshot) on a pooled reader.
  Status Read(const Body& body);
  //! Read() returning what `load` (a StatusOr<T>(SqliteConnection&)) returns.
  template <typename Load>
  auto ReadValue(Load load) -> decltype(load(std::declval<SqliteConnection&>())) {
    std::optional<decltype(load(std::declval<SqliteConnection&>()))> out;
    Status status = Read([&](SqliteConnection& db) {
      out.emplace(load(db));
      return out->status();
    });
    if (!status.ok()) return status;
    return std::move(*out);
  }
  //! Loads statement `id`, checks `expected_version`, applies `change`, bumps
  //! the version and writes it with history and audit row `action`.
  StatusOr<CompetenceStatement> EditStatement(
      int64_t id, int64_t expected_version, const std::string& action,
      const std::function<void(CompetenceStatement&)>& change, const Actor& actor);
  //! Appends an audit row on `db`, inside the caller's write transaction.
  StatusOr<int64_t> AppendAuditIn(SqliteConnection& db, const AuditEntry& entry);

  std::filesystem::path path_;
  SqliteStoreOptions options_;
  std::mutex writer_mutex_;
  std::unique_ptr<SqliteConnection> writer_;
  std::mutex readers_mutex_;
  std::vector<std::unique_ptr<SqliteConnection>> idle_readers_;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SQLITE_STORE_H_
