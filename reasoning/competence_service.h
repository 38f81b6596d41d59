#ifndef KENNING_REASONING_COMPETENCE_SERVICE_H_
#define KENNING_REASONING_COMPETENCE_SERVICE_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "ontology/store.h"
#include "reasoning/answer_recorder.h"
#include "reasoning/decision.h"
#include "reasoning/expert_builder.h"
#include "reasoning/model_publisher.h"
#include "reasoning/model_snapshot.h"
#include "reasoning/open_prompts.h"
#include "reasoning/semantic_space.h"
#include "reasoning/session_states.h"
#include "reasoning/statement_preview.h"

namespace kenning::reasoning {

struct ServiceOptions {
  MethodConfig method = DefaultMethod();
  std::vector<EnvironmentImages> references;  //!< raw embeddings per environment
  std::string references_name;                //!< e.g. "scene15/train"
  std::string embedder;                       //!< embedder name and version
  const SemanticSpace* semantic = nullptr;    //!< required; must outlive the service
  bool audit_assessments = true;              //!< append an audit row for every assessment
  //! Raise (or join) a human prompt when nobody knows the place; false for a
  //! read-only assessment (`kenning assess`).
  bool raise_prompts = true;
  //! Robot sessions whose state is kept in memory: the last endpoint (see
  //! Propagate) and the last action (MethodConfig::stop_hold); beyond it
  //! the least recently updated are dropped, and an answer in a dropped
  //! session propagates as after a restart (from the answer alone). One
  //! endpoint is a feature vector, ~5 kB at 1280 dimensions.
  size_t max_sessions = 4096;
};

//! One camera frame as a robot reports it.
struct Frame {
  std::string robot;
  std::string skill;         //!< empty: the default skill
  std::string session;       //!< one drive; empty: the robot's default session
  search::Vector embedding;  //!< the embedder's raw vector
  //! The frame's thumbnail JPEG, made when a prompt keeps it, for the human
  //! (null: the frame has no image).
  std::function<std::string()> thumbnail;
  std::string context_json = "{}";  //!< what the robot adds, a JSON object
  //! When the frame joins an open prompt, its observation is queued
  //! (Store::QueueObservation: written with the store's next group) rather
  //! than awaited before the assessment returns.
  bool queue_observation = false;
};

//! When a pending prompt stops waiting (the skill's prompt_timeout_s after
//! it was raised) and what its robot is told from then on.
struct PromptDeadline {
  int64_t at_ms = 0;  //!< Unix milliseconds
  ontology::FallbackAction fallback = ontology::FallbackAction::kRequestAssistance;
};

struct Assessment {
  std::string id;
  std::string robot, skill, session;
  CaZeroResult known;
  double known_threshold = 0;     //!< the method's, for an incompetent verdict
  double continue_threshold = 0;  //!< P(known) a competent verdict needed
  double expert_threshold = 0;    //!< P(statement) at which a statement applies
  double stop_hold = 0;           //!< MethodConfig::stop_hold in force (0: stops do not hold)
  ExpertResult expert;
  Decision decision;
  std::optional<PromptRef> prompt;
  Versions versions;
};

//! What other processes sharing the store (replicas on one PostgreSQL)
//! changed, as server/fleet_sync.h reads it from Store::ChangesAfter.
struct RemoteChanges {
  bool knowledge = false;          //!< statements, the graph or skills changed
  bool memories = false;           //!< experiences added or retracted by hand
  std::vector<int64_t> prompts;    //!< raised, answered or retracted there
  std::vector<int64_t> retracted;  //!< of `prompts`, those whose answer was taken back
};

//! kenning's assessment engine: CA-zero and CA-expert over an immutable
//! snapshot, feedback prompts, learning from answers, and propagation along a
//! robot's session. Durable state lives in the Store; the snapshot is derived
//! from it at Create and after each change.
//!
//! It is a facade over parts with one job each: ModelPublisher (the snapshot
//! and its rebuilds, the indexer), OpenPrompts (prompts and joining them),
//! AnswerRecorder (answers, propagation, retraction) and ExpertBuilder
//! (statement compilation); each states its own thread-safety.
//!
//! Thread-safety: Assess may run on any number of threads at once and reads
//! the snapshot published last. It waits for no writer, except that a frame
//! raising or joining a prompt is a store write and queues for the store's
//! writer like any other; an answer's transaction takes only the session
//! endpoints' lock, and only to look endpoints up. Answer and ReloadKnowledge
//! serialise among themselves and publish a new snapshot once their change
//! is committed.
//!
//! A skill's memory beyond MemoryIndexConfig::approximate_above experiences
//! is indexed (HNSW graphs, minutes at 10^6) on one background thread, never
//! on a request: until the graphs are published its new rows are searched
//! exactly, so answers are the same, only slower.
class CompetenceService {
 public:
  ~CompetenceService();
  CompetenceService(const CompetenceService&) = delete;
  CompetenceService& operator=(const CompetenceService&) = delete;

  //! Calibrates the reference space, embeds the environment names, loads the
  //! memory, statements and open prompts from `store` (which must outlive the
  //! service). InvalidArgument / NotFound name what to fix.
  static StatusOr<std::unique_ptr<CompetenceService>> Create(ontology::Store& store,
                                                             ServiceOptions options);

  //! Assesses one frame. Raises a prompt when nobody knows the place, unless
  //! an open prompt of the same robot and skill is near (then the frame joins
  //! it as an observation). InvalidArgument for a wrong dimension or NaN/Inf.
  //! `computed`, when given, is called once the computing is done, before
  //! the frame waits for any store write (a caller that admits a few
  //! assessments at a time to the cores lets the next one in there).
  StatusOr<Assessment> Assess(const Frame& frame, const ontology::Actor& actor,
                              const std::function<void()>& computed = {});

  //! What Assess would refuse the frame for (InvalidArgument), without
  //! assessing it: a caller with several frames checks them all first, so a
  //! bad one leaves nothing half done.
  Status CheckFrame(const Frame& frame) const;

  //! Records a human's answer: the prompt's frame joins the memory with the
  //! label, and so do the prompt's own frames, each with the label of the
  //! endpoint it is nearer to (Propagate).
  //!
  //! A prompt's own frames are the observations that joined it: frames of
  //! the prompt's robot and skill that Assess would have asked a human about
  //! while the prompt was open, and that were near the prompt's frame
  //! (CA-zero against the prompt's frame alone reached the known threshold).
  //! A frame near several open prompts joins the one it is most like (the
  //! highest such P(known); the older prompt on a tie). Frames that joined
  //! another prompt wait for that prompt's answer, in whatever order the
  //! answers come. Each own frame lies between two feedback points: this
  //! answer (the prompt's frame, labelled `competent`) and the previous
  //! endpoint of the frame's session — the last answer or confidently known
  //! frame there before this answer — and takes the label of the nearer one.
  //! Without a previous endpoint (a new session, a restart, a session dropped
  //! past max_sessions) only the frames this answer itself would know are
  //! labelled; the others are dropped. The answer then becomes the last
  //! endpoint of the prompt's session.
  //!
  //! One store transaction (Store::AnswerPrompt), all or nothing: on an
  //! error nothing is stored, the prompt stays open (frames keep joining it)
  //! and the same answer can be sent again. NotFound / Conflict (already
  //! answered).
  StatusOr<AnswerOutcome> Answer(int64_t prompt_id, bool competent, const std::string& comment,
                                 const ontology::Actor& actor);

  //! Takes an answer back (Store::RetractAnswer, one transaction): the
  //! experiences it added leave the memory in the snapshot published next,
  //! the prompt is open again (new frames join it, the frames propagated
  //! from the answer rejoin it) and the prompt's session forgets its
  //! endpoint, which the answer may have set. A new Answer then labels them
  //! all. NotFound; FailedPrecondition when the prompt is pending.
  //! Serialised with Answer and ReloadKnowledge.
  StatusOr<RetractOutcome> Retract(int64_t prompt_id, const std::string& reason,
                                   const ontology::Actor& actor);

  //! Rebuilds every skill's settings and statements from the store (after
  //! an edit).
  Status ReloadKnowledge();

  //! Brings the snapshot to what other processes committed to the shared
  //! store: the knowledge rebuilt when `changes.knowledge`; each prompt read
  //! again, open to joining frames while pending and closed once answered;
  //! an answered prompt's experiences (ListPromptExperiences) added to its
  //! skill's memory unless it holds them; the memory of a skill with a
  //! retracted prompt (of every skill when `changes.memories`) rebuilt from
  //! the store, and the retracted prompt's session forgets its endpoint.
  //! Returns the prompts
  //! as stored now (unknown ids left out). Serialised with Answer, Retract
  //! and ReloadKnowledge.
  StatusOr<std::vector<ontology::FeedbackPrompt>> ApplyRemote(const RemoteChanges& changes);

  //! The deadline of a prompt of skill `p.skill` raised at `p.created_at`
  //! under the settings in force; nullopt when the skill's prompts never
  //! time out or the prompt is not pending.
  std::optional<PromptDeadline> Deadline(const ontology::FeedbackPrompt& p) const;

  //! What a statement not yet saved would do (ExpertBuilder::Preview):
  //! every reference environment ranked by visual (= 1) × semantic
  //! relatedness, with graph paths, and how many of its reference images the
  //! statement alone would act on at the method's threshold.
  StatusOr<StatementPreview> Preview(const std::string& concept_text, bool competent,
                                     const std::string& text, const std::string& skill) const;

  //! Sessions whose state is kept (at most ServiceOptions::max_sessions).
  size_t session_count() const;
  //! Queued observations (Frame::queue_observation) the store did not write
  //! (their prompt was answered elsewhere first, or the store failed); each
  //! is counted, the first and every 1,000th logged.
  uint64_t observations_not_written() const { return observations_not_written_->load(); }

  //! The snapshot assessments read now.
  std::shared_ptr<const ModelSnapshot> snapshot() const { return models_.current(); }

  //! Blocks until no memory waits for its graphs (builds started by Create
  //! and Answer are published); for tools and tests that want the final state.
  void WaitForIndexing() { models_.WaitForIndexing(); }
  //! Graph builds published so far, and builds that failed (the memory keeps
  //! its previous graphs and exact tail; a later change retries).
  using IndexCounts = MemoryIndexer::Counts;
  IndexCounts index_counts() const { return models_.index_counts(); }

 private:
  CompetenceService(ontology::Store& store, ServiceOptions options);
  Status Load();
  // Every stored skill's settings applied to the service's method.
  StatusOr<std::map<std::string, SkillPolicy>> BuildPolicies() const;
  // A copy of `snap` with the stored skills' settings and statements.
  StatusOr<std::shared_ptr<ModelSnapshot>> WithKnowledge(const ModelSnapshot& snap) const;
  std::optional<PromptRef> JoinOrRaise(const ModelSnapshot& snap, const Frame& frame,
                                       const Assessment& a, const search::Vector& g,
                                       const std::vector<double>& n, const ontology::Actor& actor,
                                       Status* status);

  ontology::Store& store_;
  ServiceOptions options_;
  std::optional<ExpertBuilder> experts_;  // set by Load
  OpenPrompts open_;
  // By skill \x1f robot \x1f session; an answer's transaction reads the
  // previous endpoints (never across a store call).
  SessionStates sessions_;
  std::atomic<uint64_t> assessments_{0};
  // Shared with the store's callbacks, which may run after the service is gone.
  std::shared_ptr<std::atomic<uint64_t>> observations_not_written_ =
      std::make_shared<std::atomic<uint64_t>>(0);
  std::string id_prefix_;  // distinguishes assessment ids across restarts
  // Lock order: the writers' lock (models_), the open prompts', the store's
  // writer, the sessions' own. Last but one and last: the answers refer to
  // the models, and the models' indexer stops before the rest goes.
  ModelPublisher models_;
  AnswerRecorder answers_;
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_COMPETENCE_SERVICE_H_
