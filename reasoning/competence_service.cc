#include "reasoning/competence_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <span>
#include <unordered_set>
#include <utility>
#include <vector>

#include "ontology/clock.h"
#include "ontology/skill.h"
#include "reasoning/assessment_record.h"
#include "reasoning/competence_service_internal.h"
#include "search/embedder_validation.h"

namespace kenning::reasoning {
namespace {

using service_internal::SessionKey;
using service_internal::SkillOf;
using service_internal::ToFloats;

// What Assess refuses a frame for, in a visual space of `dim` dimensions.
Status CheckFrameIn(const Frame& frame, int dim) {
  KENNING_RETURN_IF_ERROR(search::ValidateEmbedding(
      std::span<const float>(frame.embedding.data(), static_cast<size_t>(frame.embedding.size())),
      dim));
  if (frame.robot.empty()) return InvalidArgumentError("'robot' is required: name the robot");
  return Status::Ok();
}

}  // namespace

CompetenceService::CompetenceService(ontology::Store& store, ServiceOptions options)
    : store_(store),
      options_(std::move(options)),
      sessions_(options_.max_sessions),
      id_prefix_(std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                    std::chrono::system_clock::now().time_since_epoch())
                                    .count())),
      models_(store, options_.embedder),
      answers_(store, models_, open_, sessions_, options_.embedder) {}

CompetenceService::~CompetenceService() = default;

StatusOr<std::unique_ptr<CompetenceService>> CompetenceService::Create(ontology::Store& store,
                                                                       ServiceOptions options) {
  if (options.semantic == nullptr) {
    return InvalidArgumentError("the competence service needs word vectors (--vectors)");
  }
  std::unique_ptr<CompetenceService> service(new CompetenceService(store, std::move(options)));
  KENNING_RETURN_IF_ERROR(service->Load());
  return service;
}

Status CompetenceService::Load() {
  const MethodConfig& method = options_.method;
  KENNING_ASSIGN_OR_RETURN(SpaceCalibration cal, CalibrateSpace(options_.references, method));
  KENNING_ASSIGN_OR_RETURN(VisualSpace visual, VisualSpace::Build(options_.references, method,
                                                                  cal.scale, cal.kernel_width));
  KENNING_ASSIGN_OR_RETURN(
      ExpertBuilder experts,
      ExpertBuilder::Create(options_.references, visual, *options_.semantic, method));
  experts_.emplace(std::move(experts));
  const size_t envs = visual.environment_count();

  auto snap = std::make_shared<ModelSnapshot>();
  snap->method = method;
  snap->calibration = cal;
  snap->visual = std::make_shared<const VisualSpace>(std::move(visual));
  snap->versions.method = method.name;
  snap->versions.vectors = options_.semantic->version();
  snap->versions.embedder = options_.embedder;
  snap->versions.references = options_.references_name + " (" + std::to_string(envs) +
                              " environments, " + std::to_string(cal.images) + " images)";
  char buf[160];
  std::snprintf(buf, sizeof(buf), "S*=%.6g scale=%.6g n=%lld continue_weight=%g", cal.kernel_width,
                cal.scale, static_cast<long long>(cal.images), method.continue_weight);
  snap->versions.calibration = buf;
  if (method.known_calibration.enabled) {
    std::snprintf(buf, sizeof(buf), " known=calibrated stop=%g continue=%g", StopThreshold(method),
                  ContinueThreshold(method));
    snap->versions.calibration += buf;
  }

  snap->default_policy = MakeSkillPolicy(method, {}, 0);
  // The skills' settings and statements first; then each stored skill's
  // memory beside its expert model.
  KENNING_ASSIGN_OR_RETURN(snap, WithKnowledge(*snap));
  for (const auto& [skill, policy] : snap->policies) {
    KENNING_ASSIGN_OR_RETURN(Memory memory, models_.MemoryFromStore(*snap->visual, skill));
    snap->skills[skill].memory = std::make_shared<const Memory>(std::move(memory));
  }

  ontology::PromptFilter pending;
  pending.status = ontology::PromptStatus::kPending;
  pending.with_blobs = true;
  pending.limit = 100000;
  KENNING_ASSIGN_OR_RETURN(auto prompts, store_.ListPrompts(pending));
  for (const auto& p : prompts) {
    if (auto open = OpenPrompts::FromStored(*snap->visual, p)) {
      open_.Add(p.skill, p.robot, *std::move(open));
    }
  }
  models_.Publish(std::move(snap));
  models_.ScheduleAll();
  return Status::Ok();
}

StatusOr<std::map<std::string, SkillPolicy>> CompetenceService::BuildPolicies() const {
  KENNING_ASSIGN_OR_RETURN(std::vector<ontology::Skill> skills, store_.ListSkills());
  std::map<std::string, SkillPolicy> policies;
  for (const auto& skill : skills) {
    policies[skill.name] = MakeSkillPolicy(options_.method, skill.settings, skill.version);
  }
  return policies;
}

StatusOr<std::shared_ptr<ModelSnapshot>> CompetenceService::WithKnowledge(
    const ModelSnapshot& snap) const {
  KENNING_ASSIGN_OR_RETURN(ontology::KnowledgeGraph graph, store_.LoadGraph());
  KENNING_ASSIGN_OR_RETURN(auto statements, store_.ListStatements({}));
  auto next = std::make_shared<ModelSnapshot>(snap);
  KENNING_ASSIGN_OR_RETURN(next->policies, BuildPolicies());
  KENNING_ASSIGN_OR_RETURN(next->skills,
                           experts_->Build(graph, statements, *next, next->skills,
                                           &next->versions.knowledge, &next->skipped_statements));
  return next;
}

Status CompetenceService::CheckFrame(const Frame& frame) const {
  return CheckFrameIn(frame, snapshot()->visual->dim());
}

StatusOr<Assessment> CompetenceService::Assess(const Frame& frame, const ontology::Actor& actor,
                                               const std::function<void()>& computed) {
  std::shared_ptr<const ModelSnapshot> snap = snapshot();
  const VisualSpace& visual = *snap->visual;
  KENNING_RETURN_IF_ERROR(CheckFrameIn(frame, visual.dim()));
  Assessment a;
  a.robot = frame.robot;
  a.skill = frame.skill.empty() ? ontology::kDefaultSkill : frame.skill;
  a.session = frame.session;
  const SkillPolicy& policy = snap->Policy(a.skill);
  const MethodConfig& method = policy.method;
  a.versions = snap->versions;
  a.versions.settings = policy.summary;
  a.known_threshold = StopThreshold(method);
  a.continue_threshold = ContinueThreshold(method);
  a.expert_threshold = method.expert_threshold;
  a.id = "a" + id_prefix_ + "-" + std::to_string(++assessments_);

  search::Vector g = visual.Features(frame.embedding);
  const SkillModel& model = snap->Skill(a.skill);
  const bool has_statements = model.expert->statement_count() > 0;
  VisualSpace::Distributions dist = visual.Distribute(g, has_statements);
  const std::vector<double>& n = dist.neighbourhood;
  a.known =
      AssessCaZero(*model.memory, g, n, snap->calibration.kernel_width, method, dist.reference_d2);
  if (has_statements) a.expert = model.expert->Assess(dist.relatedness, 3, dist.membership);
  a.decision = Decide(a.known, a.expert);
  a.stop_hold = method.stop_hold;

  const std::string session = SessionKey(a.skill, a.robot, a.session);
  if (method.stop_hold > 0 && a.decision.action == Action::kAskHuman) {
    if (sessions_.LastAction(session) == Action::kRequestAssistance) {
      a.decision = HoldStop(a.decision, a.known, a.expert, a.known_threshold,
                            method.expert_threshold, method.stop_hold);
    }
  }
  if (computed) computed();
  Status write_status;
  if (a.decision.action == Action::kAskHuman && options_.raise_prompts) {
    a.prompt = JoinOrRaise(*snap, frame, a, g, n, actor, &write_status);
    if (a.prompt && a.prompt->timed_out) {
      a.decision = Fallback(policy.fallback == ontology::FallbackAction::kContinue, a.known);
    }
  }
  if (a.known.verdict != Verdict::kUnknown || method.stop_hold > 0) {
    std::optional<Endpoint> endpoint;
    if (a.known.verdict != Verdict::kUnknown) {
      endpoint = Endpoint{g, a.known.verdict == Verdict::kCompetent};
    }
    sessions_.Record(session, a.decision.action, std::move(endpoint));
  }
  if (!write_status.ok()) return write_status.WithContext("recording the prompt failed");
  if (options_.audit_assessments) {
    auto appended = store_.AppendAudit(AssessmentAuditEntry(frame, a, actor));
    if (!appended.ok()) return appended.status().WithContext("recording the assessment failed");
  }
  return a;
}

std::optional<PromptRef> CompetenceService::JoinOrRaise(
    const ModelSnapshot& snap, const Frame& frame, const Assessment& a, const search::Vector& g,
    const std::vector<double>& n, const ontology::Actor& actor, Status* status) {
  auto join = [&](int64_t prompt_id) {
    ontology::ObservationDraft obs{
        frame.robot,       frame.session, a.skill,  ToFloats(frame.embedding),
        options_.embedder, a.id,          prompt_id};
    if (!frame.queue_observation) return store_.AddObservation(obs, actor).status();
    // The prompt is open here; an answer through another replica that this
    // one has not heard of yet makes the write fail, and the frame stays
    // with the prompt it was told of (its observation not learned from).
    return store_.QueueObservation(
        std::move(obs), actor, [lost = observations_not_written_, prompt_id](const Status& s) {
          if (s.ok()) return;
          // The first and every 1,000th: a failing disk refuses every write.
          const uint64_t n = lost->fetch_add(1) + 1;
          if (n != 1 && n % 1000 != 0) return;
          std::fprintf(stderr,
                       "kenning: a queued observation of prompt %lld was not written (%llu so "
                       "far, kenning_observations_not_written_total): %s\n",
                       static_cast<long long>(prompt_id), static_cast<unsigned long long>(n),
                       s.ToString().c_str());
        });
  };
  auto raise = [&] {
    ontology::PromptDraft draft;
    draft.robot = frame.robot;
    draft.skill = a.skill;
    draft.session = frame.session;
    if (frame.thumbnail) draft.thumbnail_jpeg = frame.thumbnail();
    draft.embedding = ToFloats(frame.embedding);
    draft.embedder = options_.embedder;
    draft.p_known = a.known.p_known;
    draft.context_json = frame.context_json.empty() ? "{}" : frame.context_json;
    return store_.CreatePrompt(draft, actor);
  };
  return open_.JoinOrRaise(snap, a.skill, frame.robot, g, n, join, raise, status);
}

StatusOr<AnswerOutcome> CompetenceService::Answer(int64_t prompt_id, bool competent,
                                                  const std::string& comment,
                                                  const ontology::Actor& actor) {
  return answers_.Answer(prompt_id, competent, comment, actor);
}

StatusOr<RetractOutcome> CompetenceService::Retract(int64_t prompt_id, const std::string& reason,
                                                    const ontology::Actor& actor) {
  return answers_.Retract(prompt_id, reason, actor);
}

Status CompetenceService::ReloadKnowledge() {
  std::unique_lock<std::mutex> write_lock = models_.LockWriters();
  KENNING_ASSIGN_OR_RETURN(std::shared_ptr<ModelSnapshot> next, WithKnowledge(*snapshot()));
  models_.Publish(std::move(next));
  return Status::Ok();
}

StatusOr<std::vector<ontology::FeedbackPrompt>> CompetenceService::ApplyRemote(
    const RemoteChanges& changes) {
  std::unique_lock<std::mutex> write_lock = models_.LockWriters();
  std::shared_ptr<const ModelSnapshot> snap = snapshot();
  if (changes.knowledge) {
    KENNING_ASSIGN_OR_RETURN(std::shared_ptr<ModelSnapshot> next, WithKnowledge(*snap));
    snap = next;
    models_.Publish(std::move(next));
  }
  std::set<std::string> rebuilt;  // skills whose memory is read again whole
  if (changes.memories) {
    for (const auto& [skill, policy] : snap->policies) rebuilt.insert(skill);
  }
  std::map<std::string, std::vector<int64_t>> answered;  // skill -> prompts
  std::vector<ontology::FeedbackPrompt> prompts;
  // Once each: a prompt raised and answered in one batch of changes is named twice.
  const std::set<int64_t> ids(changes.prompts.begin(), changes.prompts.end());
  for (int64_t id : ids) {
    auto p = store_.GetPrompt(id);
    if (p.status().code() == StatusCode::kNotFound) continue;
    KENNING_RETURN_IF_ERROR(p.status());
    const std::string skill = SkillOf(*p);
    const bool retracted = std::find(changes.retracted.begin(), changes.retracted.end(), id) !=
                           changes.retracted.end();
    if (p->status == ontology::PromptStatus::kPending) {
      if (auto open = OpenPrompts::FromStored(*snap->visual, *p)) {
        open_.Add(skill, p->robot, *std::move(open));
      }
    } else {
      open_.Close(skill, p->robot, id);
      answered[skill].push_back(id);
    }
    if (retracted) {
      rebuilt.insert(skill);  // the memory keeps no vectors to take rows out
      sessions_.Forget(SessionKey(skill, p->robot, p->session));
    }
    prompts.push_back(*std::move(p));
  }
  auto publish = [&](const std::string& skill, Memory memory) {
    auto next = std::make_shared<ModelSnapshot>(*snap);
    next->skills[skill].memory = std::make_shared<const Memory>(std::move(memory));
    snap = next;
    models_.PublishMemory(std::move(next), skill);
  };
  for (const std::string& skill : rebuilt) {
    KENNING_ASSIGN_OR_RETURN(Memory memory, models_.MemoryFromStore(*snap->visual, skill));
    publish(skill, std::move(memory));
  }
  // An answer elsewhere adds its experiences, unless the memory has them
  // (loaded at start, or applied before).
  for (const auto& [skill, of_skill] : answered) {
    if (rebuilt.count(skill) > 0) continue;
    std::vector<Experience> learned;
    for (int64_t id : of_skill) {
      KENNING_ASSIGN_OR_RETURN(std::vector<Experience> added,
                               models_.PromptExperiences(*snap->visual, id));
      for (Experience& e : added) learned.push_back(std::move(e));
    }
    const Memory& memory = *snap->Skill(skill).memory;
    std::unordered_set<int64_t> fresh;
    for (const Experience& e : learned) fresh.insert(e.id);
    for (size_t i = 0; i < memory.size() && !fresh.empty(); ++i) fresh.erase(memory.entry(i).id);
    // Each once, and none the memory holds.
    std::erase_if(learned, [&](const Experience& e) { return fresh.erase(e.id) == 0; });
    if (learned.empty()) continue;
    KENNING_ASSIGN_OR_RETURN(Memory grown, memory.With(*snap->visual, learned));
    publish(skill, std::move(grown));
  }
  return prompts;
}

std::optional<PromptDeadline> CompetenceService::Deadline(const ontology::FeedbackPrompt& p) const {
  if (p.status != ontology::PromptStatus::kPending) return std::nullopt;
  const std::shared_ptr<const ModelSnapshot> snap = snapshot();  // held while read
  const SkillPolicy& policy = snap->Policy(p.skill);
  if (policy.prompt_timeout_ms <= 0) return std::nullopt;
  auto created = ontology::ParseUtcMillis(p.created_at);
  if (!created.ok()) return std::nullopt;
  return PromptDeadline{*created + policy.prompt_timeout_ms, policy.fallback};
}

StatusOr<StatementPreview> CompetenceService::Preview(const std::string& concept_text,
                                                      bool competent, const std::string& text,
                                                      const std::string& skill) const {
  std::shared_ptr<const ModelSnapshot> snap = snapshot();
  KENNING_ASSIGN_OR_RETURN(ontology::KnowledgeGraph graph, store_.LoadGraph());
  ontology::CompetenceStatement draft;
  draft.polarity = competent ? ontology::Polarity::kCompetent : ontology::Polarity::kNotCompetent;
  draft.concept_text = concept_text;
  draft.source_text = text;
  draft.skill = skill;
  return experts_->Preview(graph, draft, *snap);
}

size_t CompetenceService::session_count() const { return sessions_.size(); }

}  // namespace kenning::reasoning
