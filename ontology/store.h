#ifndef KENNING_ONTOLOGY_STORE_H_
#define KENNING_ONTOLOGY_STORE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/status_or.h"
#include "ontology/api_token.h"
#include "ontology/audit_record.h"
#include "ontology/change_feed.h"
#include "ontology/competence_statement.h"
#include "ontology/concept.h"
#include "ontology/knowledge.h"
#include "ontology/knowledge_graph.h"
#include "ontology/memory_records.h"
#include "ontology/reference_records.h"
#include "ontology/skill.h"

namespace kenning::ontology {

struct StatementFilter {
  std::string skill;  //!< empty: every skill
  bool include_deleted = false;
};

//! A human's answer to a feedback prompt.
struct PromptAnswer {
  bool competent = false;
  std::string comment;
};

//! The experiences an answer propagates to: from the prompt as answered and
//! the observations that joined it (see Store::AnswerPrompt).
using PropagateAnswer = std::function<StatusOr<std::vector<ExperienceDraft>>(
    const FeedbackPrompt& answered, const std::vector<Observation>& observations)>;

//! An answer as stored.
struct AnsweredPrompt {
  FeedbackPrompt prompt;              //!< status answered, with its experience_id
  std::vector<int64_t> observations;  //!< ids of the observations it took
  std::vector<int64_t> propagated;    //!< experience ids, in the order `propagate` gave
};

//! What RetractAnswer took back.
struct RetractedAnswer {
  FeedbackPrompt before;           //!< the prompt as it was answered
  FeedbackPrompt prompt;           //!< pending again, without an answer
  std::vector<int64_t> retracted;  //!< experience ids out of the memory, the human one first
  int64_t rejoined = 0;            //!< propagated frames that joined the prompt again
};

//! A relation between concepts given by name or alias rather than by id.
struct NamedRelation {
  std::string from;
  std::string to;
  RelationType type = RelationType::kIsA;
  std::optional<double> weight;
};

struct MergeResult {
  int64_t concepts_added = 0;
  int64_t relations_added = 0;
  int64_t aliases_added = 0;  //!< to concepts that existed
  int64_t left_out = 0;       //!< aliases held by others, edges that would close a cycle
};

enum class ImportMode {
  kIntoEmpty,  //!< FailedPrecondition unless no concept, relation or statement exists
  kReplace,    //!< removes the current knowledge (history included) first
};

//! Durable state of kenning: the knowledge experts maintain, CA-zero's memory,
//! prompts, tokens, reference sets, calibration reports and the audit trail.
//!
//! Contract for every implementation (SqliteStore, PostgresStore):
//! - Every mutating call is one atomic transaction that also appends its audit
//!   row (actor, action, entity, before/after); when it returns ok the change
//!   is durable (survives kill -9 and power loss as far as fsync allows).
//! - Statement edits are optimistic: a stale `expected_version` is Conflict
//!   and changes nothing. Deletion is soft and keeps history.
//! - Errors: NotFound for unknown ids, Conflict for duplicates/stale versions,
//!   InvalidArgument for bad input, DataLoss for corrupt stored data,
//!   Unavailable when the database is busy past the timeout or cannot be
//!   reached (retry).
//! - Thread-safe: calls may come from any thread; readers never wait for the
//!   writer.
class Store {
 public:
  virtual ~Store() = default;

  // Skills. Names follow ontology/skill.h's SkillName (case-insensitive,
  // stored folded); kDefaultSkill always exists.
  //! The skill named `name` folded; InvalidArgument for a name SkillName
  //! refuses, Conflict when it exists.
  virtual StatusOr<Skill> CreateSkill(const std::string& name, const std::string& description,
                                      const Actor& actor) = 0;
  virtual StatusOr<std::vector<Skill>> ListSkills() = 0;
  //! The skill named `name` (folded first); NotFound when there is none.
  virtual StatusOr<Skill> GetSkill(const std::string& name) = 0;
  //! Replaces the skill's settings (the whole SkillSettings; unset fields
  //! fall back to the method's) and adds 1 to its version, with one audit row
  //! "skill.settings" holding before and after. InvalidArgument for settings
  //! ValidateSkillSettings refuses, NotFound for an unknown skill, Conflict
  //! (naming the current version) when `expected_version` is stale.
  virtual StatusOr<Skill> UpdateSkillSettings(const std::string& name, int64_t expected_version,
                                              const SkillSettings& settings,
                                              const Actor& actor) = 0;

  // Concepts and relations (rules: ontology/knowledge_graph.h).
  virtual StatusOr<Concept> CreateConcept(const ConceptDraft& draft, const Actor& actor) = 0;
  virtual StatusOr<Concept> UpdateConcept(int64_t id, const ConceptDraft& draft,
                                          const Actor& actor) = 0;
  //! FailedPrecondition while relations use the concept.
  virtual Status DeleteConcept(int64_t id, const Actor& actor) = 0;
  virtual StatusOr<Relation> AddRelation(const RelationDraft& draft, const Actor& actor) = 0;
  virtual Status DeleteRelation(int64_t id, const Actor& actor) = 0;
  //! Adds, in one transaction with one audit row, the concepts whose name is
  //! not taken yet, the aliases a concept of that name lacks, and the
  //! relations not present yet (for seeding and bulk edits). What the graph
  //! already says otherwise wins: an alias another concept holds and an edge
  //! that would close an is_a cycle are left out (counted, and listed in the
  //! audit row). A relation naming an unknown concept is NotFound; nothing
  //! is added then.
  virtual StatusOr<MergeResult> MergeGraph(const std::vector<ConceptDraft>& concepts,
                                           const std::vector<NamedRelation>& relations,
                                           const Actor& actor) = 0;
  //! All concepts and relations as one consistent graph.
  virtual StatusOr<KnowledgeGraph> LoadGraph() = 0;

  // Competence statements.
  virtual StatusOr<CompetenceStatement> CreateStatement(const StatementDraft& draft,
                                                        const Actor& actor) = 0;
  virtual StatusOr<CompetenceStatement> GetStatement(int64_t id) = 0;
  virtual StatusOr<std::vector<CompetenceStatement>> ListStatements(
      const StatementFilter& filter) = 0;
  //! Conflict (naming the current version) when `expected_version` is stale.
  virtual StatusOr<CompetenceStatement> UpdateStatement(int64_t id, int64_t expected_version,
                                                        const StatementDraft& draft,
                                                        const Actor& actor) = 0;
  virtual StatusOr<CompetenceStatement> DeleteStatement(int64_t id, int64_t expected_version,
                                                        const Actor& actor) = 0;
  //! Every version of a statement, oldest first (deletion included).
  virtual StatusOr<std::vector<CompetenceStatement>> StatementHistory(int64_t id) = 0;

  // Knowledge as a whole (ids, times and versions are kept exactly).
  virtual StatusOr<Knowledge> ExportKnowledge() = 0;
  virtual Status ImportKnowledge(const Knowledge& knowledge, ImportMode mode,
                                 const Actor& actor) = 0;

  // CA-zero memory.
  virtual StatusOr<int64_t> AddExperience(const ExperienceDraft& draft, const Actor& actor) = 0;
  //! All or nothing, one audit row; returns the ids in order.
  virtual StatusOr<std::vector<int64_t>> AddExperiences(const std::vector<ExperienceDraft>& drafts,
                                                        const Actor& actor) = 0;
  //! Active (not retracted) experiences of a skill, by id.
  virtual StatusOr<std::vector<MemoryExperience>> ListExperiences(const std::string& skill) = 0;
  //! Active experiences an answer to prompt `prompt_id` added (its human
  //! experience and those propagated from it), by id.
  virtual StatusOr<std::vector<MemoryExperience>> ListPromptExperiences(int64_t prompt_id) = 0;
  //! Retracts the propagated experiences of one batch; returns how many.
  virtual StatusOr<int64_t> RetractBatch(const std::string& batch, const Actor& actor) = 0;

  // Observations awaiting propagation.
  //! Stores a frame that joined the pending prompt `draft.prompt_id`, in one
  //! transaction that checks the prompt is still pending: NotFound for an
  //! unknown prompt, FailedPrecondition once it was answered (the frame then
  //! needs a prompt of its own).
  virtual StatusOr<int64_t> AddObservation(const ObservationDraft& draft, const Actor& actor) = 0;
  //! AddObservation without waiting: checks the draft (InvalidArgument, as
  //! AddObservation), queues its write and returns. The write runs with the
  //! next group of writes, led by the store's own thread or by another
  //! write waiting in line; every write this process starts later (an
  //! answer to the prompt) commits after it. `done`, when given, gets the
  //! write's status (AddObservation's errors) on the thread that led its
  //! group, with no lock of the store held: it must not block, nor take a
  //! lock a caller of the store may hold while it writes. A write still queued
  //! when the store closes is written first; one queued when the process is
  //! killed is lost. Unavailable, and nothing queued, while 10,000 writes
  //! wait (a store that does not keep up).
  virtual Status QueueObservation(ObservationDraft draft, Actor actor,
                                  std::function<void(const Status&)> done) = 0;

  // Feedback prompts.
  virtual StatusOr<FeedbackPrompt> CreatePrompt(const PromptDraft& draft, const Actor& actor) = 0;
  virtual StatusOr<FeedbackPrompt> GetPrompt(int64_t id) = 0;
  //! Newest first.
  virtual StatusOr<std::vector<FeedbackPrompt>> ListPrompts(const PromptFilter& filter) = 0;
  //! How many prompts have `status`, counted in the store (no rows loaded).
  virtual StatusOr<int64_t> CountPrompts(PromptStatus status) = 0;
  //! Records a human's answer as ONE transaction: the prompt's answer and
  //! status, the human experience of its frame, the experiences `propagate`
  //! makes of the prompt's observations (which are removed), and one audit row
  //! "prompt.answer" naming all of them. All or nothing: after an error, or a
  //! crash before the commit, the prompt is still pending with its
  //! observations, and answering it again succeeds. Conflict when the prompt
  //! was already answered, NotFound for an unknown id, InvalidArgument for a
  //! propagated draft without an embedding (nothing is written then).
  //!
  //! The prompt's observations are those that joined it (ObservationDraft::
  //! prompt_id), and rows from schema version 2, which named no prompt, of
  //! the prompt's robot, session and skill. `propagate` (may be empty: nothing
  //! propagated) gets the prompt as answered and those observations in id
  //! order; it runs inside the transaction on the writer connection, so it
  //! must not call the store. Its error rolls everything back and is returned.
  virtual StatusOr<AnsweredPrompt> AnswerPrompt(int64_t id, const PromptAnswer& answer,
                                                const PropagateAnswer& propagate,
                                                const Actor& actor) = 0;
  //! AnswerPrompt with nothing propagated; the prompt as answered.
  StatusOr<FeedbackPrompt> AnswerPrompt(int64_t id, const PromptAnswer& answer,
                                        const Actor& actor) {
    KENNING_ASSIGN_OR_RETURN(AnsweredPrompt answered, AnswerPrompt(id, answer, nullptr, actor));
    return std::move(answered.prompt);
  }

  //! Takes an answer back as ONE transaction: every active experience the
  //! answer added (its human experience and those propagated from it, by
  //! prompt id) is retracted; the propagated frames join the prompt again as
  //! observations, so the next answer labels them once more; the prompt is
  //! pending again without answer, comment or experience; one audit row
  //! "prompt.retract" holds the answer before, the reason, and what was
  //! retracted. NotFound for an unknown id, FailedPrecondition when the
  //! prompt is pending (nothing to take back). All or nothing.
  virtual StatusOr<RetractedAnswer> RetractAnswer(int64_t id, const std::string& reason,
                                                  const Actor& actor) = 0;

  // API tokens.
  //! `expires_at` empty: never. The plaintext is returned here only.
  virtual StatusOr<NewToken> CreateToken(const std::string& name, Role role,
                                         const std::string& expires_at, const Actor& actor) = 0;
  //! The token's record, or Unauthenticated for unknown, expired or revoked.
  virtual StatusOr<ApiToken> VerifyToken(const std::string& plaintext) = 0;
  virtual Status RevokeToken(int64_t id, const Actor& actor) = 0;
  virtual StatusOr<std::vector<ApiToken>> ListTokens() = 0;

  // Reference environments and calibration.
  //! Stores the set (replacing the current one) and returns its id.
  virtual StatusOr<int64_t> SaveReferenceSet(const ReferenceSetRecord& set, const Actor& actor) = 0;
  //! The current set; NotFound when none was saved.
  virtual StatusOr<ReferenceSetRecord> LoadReferenceSet() = 0;
  virtual StatusOr<int64_t> SaveCalibrationReport(const CalibrationRecord& report,
                                                  const Actor& actor) = 0;
  //! The newest report for the space ("" = any space); NotFound when none.
  virtual StatusOr<CalibrationRecord> LatestCalibrationReport(const std::string& space) = 0;

  // Audit trail.
  //! Appends a row for an event the store does not record by itself, such as
  //! an assessment: action "assess", entity "robot", details {"inputs": a
  //! summary (no raw embeddings), "outputs", "method", "versions"} as
  //! reasoning/assessment_record.h defines them. Returns
  //! its seq. The row's time is `entry.time` (the event's) when set, else
  //! now. InvalidArgument when actor or action is empty, details is not a
  //! JSON object, or the time is not FormatUtcMillis's form.
  virtual StatusOr<int64_t> AppendAudit(const AuditEntry& entry) = 0;
  //! Appends several rows in one transaction (one fsync): for callers that
  //! queue assessments and commit them in groups. All or nothing.
  virtual StatusOr<std::vector<int64_t>> AppendAudits(const std::vector<AuditEntry>& entries) = 0;
  //! Streams matching rows in seq order; stops early when `sink` returns false.
  virtual Status QueryAudit(const AuditFilter& filter,
                            const std::function<bool(const AuditRecord&)>& sink) = 0;
  //! Walks the whole chain (one consistent snapshot).
  virtual StatusOr<AuditVerification> VerifyAudit() = 0;

  // Changes of other writers (other processes sharing the database).
  //! The seq of the newest audit row (0 for an empty trail): where a reader
  //! of ChangesAfter starts when it has just loaded the store's state.
  virtual StatusOr<int64_t> AuditHeadSeq() = 0;
  //! The writes (audit rows of every action but "assess") committed after
  //! audit row `after_seq`, at most `limit` rows looked at, without those
  //! this instance wrote itself.
  virtual StatusOr<ChangePage> ChangesAfter(int64_t after_seq, size_t limit) = 0;
  //! A wake-up for ChangesAfter; null when the backend has none (poll it).
  virtual StatusOr<std::unique_ptr<ChangeSignal>> OpenChangeSignal() {
    return std::unique_ptr<ChangeSignal>();
  }
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_STORE_H_
