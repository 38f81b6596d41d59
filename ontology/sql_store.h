#ifndef KENNING_ONTOLOGY_SQL_STORE_H_
#define KENNING_ONTOLOGY_SQL_STORE_H_

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "ontology/clock.h"
#include "ontology/sql_connection.h"
#include "ontology/store.h"

namespace kenning::ontology {

//! The Store contract written once in SQL (ontology/sql_connection.h's
//! dialect) over two transactions a backend provides: SqliteStore and
//! PostgresStore. Conflicts (stale versions, answering an answered prompt)
//! are audited with outcome "conflict" in a transaction of their own.
//! Thread-safe when the backend's transactions are.
class SqlStore : public Store {
 public:
  //! Checks that the backend stopped the queued writes (StopQueuedWrites).
  ~SqlStore() override;

  StatusOr<Skill> CreateSkill(const std::string& name, const std::string& description,
                              const Actor& actor) final;
  StatusOr<std::vector<Skill>> ListSkills() final;
  StatusOr<Skill> GetSkill(const std::string& name) final;
  StatusOr<Skill> UpdateSkillSettings(const std::string& name, int64_t expected_version,
                                      const SkillSettings& settings, const Actor& actor) final;

  StatusOr<Concept> CreateConcept(const ConceptDraft& draft, const Actor& actor) final;
  StatusOr<Concept> UpdateConcept(int64_t id, const ConceptDraft& draft, const Actor& actor) final;
  Status DeleteConcept(int64_t id, const Actor& actor) final;
  StatusOr<Relation> AddRelation(const RelationDraft& draft, const Actor& actor) final;
  Status DeleteRelation(int64_t id, const Actor& actor) final;
  StatusOr<MergeResult> MergeGraph(const std::vector<ConceptDraft>& concepts,
                                   const std::vector<NamedRelation>& relations,
                                   const Actor& actor) final;
  StatusOr<KnowledgeGraph> LoadGraph() final;

  StatusOr<CompetenceStatement> CreateStatement(const StatementDraft& draft,
                                                const Actor& actor) final;
  StatusOr<CompetenceStatement> GetStatement(int64_t id) final;
  StatusOr<std::vector<CompetenceStatement>> ListStatements(const StatementFilter& filter) final;
  StatusOr<CompetenceStatement> UpdateStatement(int64_t id, int64_t expected_version,
                                                const StatementDraft& draft,
                                                const Actor& actor) final;
  StatusOr<CompetenceStatement> DeleteStatement(int64_t id, int64_t expected_version,
                                                const Actor& actor) final;
  StatusOr<std::vector<CompetenceStatement>> StatementHistory(int64_t id) final;

  StatusOr<Knowledge> ExportKnowledge() final;
  Status ImportKnowledge(const Knowledge& knowledge, ImportMode mode, const Actor& actor) final;

  StatusOr<int64_t> AddExperience(const ExperienceDraft& draft, const Actor& actor) final;
  StatusOr<std::vector<int64_t>> AddExperiences(const std::vector<ExperienceDraft>& drafts,
                                                const Actor& actor) final;
  StatusOr<std::vector<MemoryExperience>> ListExperiences(const std::string& skill) final;
  StatusOr<std::vector<MemoryExperience>> ListPromptExperiences(int64_t prompt_id) final;
  StatusOr<int64_t> RetractBatch(const std::string& batch, const Actor& actor) final;

  StatusOr<int64_t> AddObservation(const ObservationDraft& draft, const Actor& actor) final;
  Status QueueObservation(ObservationDraft draft, Actor actor,
                          std::function<void(const Status&)> done) final;

  StatusOr<FeedbackPrompt> CreatePrompt(const PromptDraft& draft, const Actor& actor) final;
  StatusOr<FeedbackPrompt> GetPrompt(int64_t id) final;
  StatusOr<std::vector<FeedbackPrompt>> ListPrompts(const PromptFilter& filter) final;
  StatusOr<int64_t> CountPrompts(PromptStatus status) final;
  using Store::AnswerPrompt;
  StatusOr<AnsweredPrompt> AnswerPrompt(int64_t id, const PromptAnswer& answer,
                                        const PropagateAnswer& propagate, const Actor& actor) final;
  StatusOr<RetractedAnswer> RetractAnswer(int64_t id, const std::string& reason,
                                          const Actor& actor) final;

  StatusOr<NewToken> CreateToken(const std::string& name, Role role, const std::string& expires_at,
                                 const Actor& actor) final;
  StatusOr<ApiToken> VerifyToken(const std::string& plaintext) final;
  Status RevokeToken(int64_t id, const Actor& actor) final;
  StatusOr<std::vector<ApiToken>> ListTokens() final;

  StatusOr<int64_t> SaveReferenceSet(const ReferenceSetRecord& set, const Actor& actor) final;
  StatusOr<ReferenceSetRecord> LoadReferenceSet() final;
  StatusOr<int64_t> SaveCalibrationReport(const CalibrationRecord& report,
                                          const Actor& actor) final;
  StatusOr<CalibrationRecord> LatestCalibrationReport(const std::string& space) final;

  StatusOr<int64_t> AppendAudit(const AuditEntry& entry) final;
  StatusOr<std::vector<int64_t>> AppendAudits(const std::vector<AuditEntry>& entries) final;
  Status QueryAudit(const AuditFilter& filter,
                    const std::function<bool(const AuditRecord&)>& sink) final;
  StatusOr<AuditVerification> VerifyAudit() final;

  StatusOr<int64_t> AuditHeadSeq() final;
  StatusOr<ChangePage> ChangesAfter(int64_t after_seq, size_t limit) final;

 protected:
  using Body = std::function<Status(SqlConnection&)>;

  explicit SqlStore(Clock clock) : clock_(std::move(clock)) {}

  //! Writes the queued writes (QueueObservation) and stops their thread.
  //! Every backend's destructor calls it before closing its connections:
  //! the thread runs WriteTransaction. Idempotent.
  void StopQueuedWrites();

  //! Runs `body` in one write transaction that is serialised with every
  //! other writer of the database (other processes included), so that the
  //! audit head it reads is the last one; commits when `body` returns ok,
  //! else rolls back.
  virtual Status WriteTransaction(const Body& body) = 0;
  //! Runs `body` on one consistent read-only snapshot of the last committed
  //! state, without waiting for the writer.
  virtual Status ReadTransaction(const Body& body) = 0;

 private:
  std::string Now() const;
  //! WriteTransaction; when it fails with Conflict, `failure` (if given an
  //! action) is audited with outcome "conflict" and the error message in its
  //! details.
  Status Write(const Body& body, const AuditEntry* failure = nullptr);
  //! WriteTransaction, noting in own_ the changes it committed.
  Status WriteTransactionNoting(const Body& body);
  //! Runs `body` in a write transaction it may share with the bodies of
  //! other threads waiting at the same time (group commit: one commit, one
  //! flush to disk, for all of them). Each body runs inside its own savepoint,
  //! in arrival order, so a failing body undoes only its own changes; every
  //! caller returns after the commit that holds its changes, with its body's
  //! status, or the commit's error when the commit failed. A body may run on
  //! the thread of another write in its group: it must not take a lock that a
  //! caller of the store may hold while it waits (the bodies take at most the
  //! sessions' mutex, below the store's writer in the lock order).
  Status GroupWrite(const Body& body);
  struct PendingWrite;
  //! Takes the next group from the queue (group_mu_ held by `lock`, no
  //! leader running), runs it, wakes its callers and the next in line; the
  //! queued writes of the group, done, for FinishQueued (lock released).
  std::vector<std::unique_ptr<PendingWrite>> LeadGroup(std::unique_lock<std::mutex>& lock,
                                                       const PendingWrite* self);
  //! Notes a queued write's audit seqs and tells its caller; no lock held.
  void FinishQueued(std::vector<std::unique_ptr<PendingWrite>> finished);
  //! Queues `body` (owning what it reads) to run in a later group and
  //! returns; `done` gets its status on the thread that led the group (the
  //! store's, or another write's), no lock held. Unavailable past kMaxQueued.
  Status QueueWrite(Body body, std::function<void(const Status&)> done);
  //! The thread of queued writes: leads a group whenever one is first in
  //! line and no other write leads.
  void QueueLoop();
  //! Runs `group` (non-empty) in one WriteTransaction, setting each one's status.
  void RunGroup(const std::vector<PendingWrite*>& group);
  //! Inserts the observation with its audit row, inside a write transaction.
  StatusOr<int64_t> InsertObservation(SqlConnection& db, const ObservationDraft& d,
                                      const Actor& actor);
  Status Read(const Body& body) { return ReadTransaction(body); }
  //! Read() returning what `load` (a StatusOr<T>(SqlConnection&)) returns.
  template <typename Load>
  auto ReadValue(Load load) -> decltype(load(std::declval<SqlConnection&>())) {
    std::optional<decltype(load(std::declval<SqlConnection&>()))> out;
    Status status = Read([&](SqlConnection& db) {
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
  StatusOr<int64_t> AppendAuditIn(SqlConnection& db, const AuditEntry& entry);
  //! Appends `n` rows in order, chained from the head; their seqs.
  StatusOr<std::vector<int64_t>> AppendAuditsIn(SqlConnection& db, const AuditEntry* entries,
                                                size_t n);

  Clock clock_;
  // The audit seqs of this instance's committed writes, kept (once
  // AuditHeadSeq or ChangesAfter was called: someone follows the changes)
  // until ChangesAfter has passed them.
  std::atomic<bool> following_{false};
  std::mutex own_mu_;
  std::set<int64_t> own_;
  // Writes waiting for a transaction, oldest first; one thread at a time
  // (the leader) takes the next group and runs it.
  std::mutex group_mu_;
  std::deque<PendingWrite*> group_queue_;
  bool group_leader_ = false;
  std::condition_variable queued_wake_;  // a queued write is first in line, or stop
  size_t queued_ = 0;                    // queued writes not yet taken into a group
  bool stop_queued_ = false;
  std::thread queue_thread_;  // started with the first queued write
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SQL_STORE_H_
