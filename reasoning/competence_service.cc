#include "reasoning/competence_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include "base/sha256.h"
#include "ontology/clock.h"
#include "ontology/skill.h"
#include "reasoning/assessment_record.h"
#include "reasoning/competence_service_internal.h"
#include "search/embedder_validation.h"

namespace kenning {
namespace {

using service_internal::Key;
using service_internal::ToVector;

// What Assess refuses a frame for, in a visual space of `dim` dimensions.
Status CheckFrameIn(const Frame& frame, int dim) {
  KENNING_RETURN_IF_ERROR(ValidateEmbedding(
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
      indexer_([this](const std::string& skill, const std::atomic<bool>& cancel) {
        return IndexSkill(skill, cancel);
      }) {}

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
  const Eigen::Index envs = static_cast<Eigen::Index>(visual.environment_count());
  const Eigen::Index dim = static_cast<Eigen::Index>(options_.semantic->dim());
  env_words_raw_.resize(envs, dim);
  env_words_unit_.resize(envs, dim);
  for (Eigen::Index e = 0; e < envs; ++e) {
    const EnvironmentImages& env = options_.references[static_cast<size_t>(e)];
    auto p = options_.semantic->Embed(env.phrase.empty() ? env.name : env.phrase);
    if (!p.ok()) {
      return p.status().WithContext("reference environment '" +
                                    visual.name(static_cast<size_t>(e)) +
                                    "' has no word vector; rename it or add an alias");
    }
    env_words_raw_.row(e) = p->raw.transpose();
    env_words_unit_.row(e) = p->unit.transpose();
  }

  auto snap = std::make_shared<ModelSnapshot>();
  snap->method = method;
  snap->calibration = cal;
  snap->visual = std::make_shared<const VisualSpace>(std::move(visual));
  snap->versions.method = method.name;
  snap->versions.vectors = options_.semantic->version();
  snap->versions.embedder = options_.embedder;
  snap->versions.references = options_.references_name + " (" + std::to_string(envs) +
                              " environments, " + std::to_string(cal.images) + " images)";
  char buf[128];
  std::snprintf(buf, sizeof(buf), "S*=%.6g scale=%.6g n=%lld continue_weight=%g", cal.kernel_width,
                cal.scale, static_cast<long long>(cal.images), method.continue_weight);
  snap->versions.calibration = buf;

  snap->default_policy = MakeSkillPolicy(method, {}, 0);
  KENNING_ASSIGN_OR_RETURN(snap->policies, BuildPolicies());
  for (const auto& [skill, policy] : snap->policies) {
    KENNING_ASSIGN_OR_RETURN(Memory memory, MemoryFromStore(*snap->visual, skill));
    snap->skills[skill].memory = std::make_shared<const Memory>(std::move(memory));
  }

  KENNING_ASSIGN_OR_RETURN(ontology::KnowledgeGraph graph, store_.LoadGraph());
  KENNING_ASSIGN_OR_RETURN(auto statements, store_.ListStatements({}));
  KENNING_ASSIGN_OR_RETURN(snap->skills,
                           BuildExperts(graph, statements, *snap, std::move(snap->skills),
                                        &snap->versions.knowledge, &snap->skipped_statements));

  ontology::PromptFilter pending;
  pending.status = ontology::PromptStatus::kPending;
  pending.with_blobs = true;
  pending.limit = 100000;
  KENNING_ASSIGN_OR_RETURN(auto prompts, store_.ListPrompts(pending));
  for (const auto& p : prompts) {
    if (auto open = StoredOpenPrompt(*snap->visual, p)) {
      open_[Key(p.skill, p.robot)].push_back(*std::move(open));
    }
  }
  Publish(snap);
  for (const auto& [name, model] : snap->skills) ScheduleIndexing(*snap, name);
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

StatusOr<Memory> CompetenceService::MemoryFromStore(const VisualSpace& visual,
                                                    const std::string& skill) const {
  KENNING_ASSIGN_OR_RETURN(auto stored, store_.ListExperiences(skill));
  std::vector<Experience> items;
  for (const auto& h : stored) {
    // Vectors of another embedder are not comparable with this space.
    if (h.embedder != options_.embedder || static_cast<int>(h.embedding.size()) != visual.dim()) {
      continue;
    }
    items.push_back({h.id, h.competent, h.source, ToVector(h.embedding)});
  }
  return Memory::Build(visual, items);
}

void CompetenceService::ScheduleIndexing(const ModelSnapshot& snap, const std::string& skill) {
  auto it = snap.skills.find(skill);
  if (it == snap.skills.end() || !it->second.memory->NeedsIndex(*snap.visual)) return;
  indexer_.Schedule(skill);
}

std::optional<bool> CompetenceService::IndexSkill(const std::string& skill,
                                                  const std::atomic<bool>& cancel) {
  // Build over the memory published now; answers meanwhile append to newer
  // memories, which adopt the graphs and search the rows after them exactly.
  std::shared_ptr<const ModelSnapshot> snap = snapshot();
  std::shared_ptr<const Memory> memory = snap->Skill(skill).memory;
  if (!memory->NeedsIndex(*snap->visual)) return std::nullopt;
  StatusOr<Memory> indexed = memory->Indexed(*snap->visual, &cancel);
  if (!indexed.ok()) return false;
  std::lock_guard<std::mutex> write_lock(write_mu_);
  std::shared_ptr<const ModelSnapshot> now = snapshot();
  Memory adopted = now->Skill(skill).memory->WithGraphsOf(*indexed);
  if (adopted.indexed_rows() != indexed->size()) return false;
  auto next = std::make_shared<ModelSnapshot>(*now);
  next->skills[skill].memory = std::make_shared<const Memory>(std::move(adopted));
  Publish(next);
  ScheduleIndexing(*next, skill);  // rows answered during the build
  return true;
}

void CompetenceService::WaitForIndexing() { indexer_.Wait(); }

StatusOr<std::map<std::string, SkillModel>> CompetenceService::BuildExperts(
    const ontology::KnowledgeGraph& graph,
    const std::vector<ontology::CompetenceStatement>& statements, const ModelSnapshot& snap,
    std::map<std::string, SkillModel> skills, std::string* digest,
    std::vector<std::string>* skipped) const {
  const VisualSpace& visual = *snap.visual;
  std::map<std::string, std::vector<ExpertStatement>> by_skill;
  std::string fingerprint;
  skipped->clear();
  for (const auto& s : statements) {
    if (s.deleted) continue;
    fingerprint += std::to_string(s.id) + ":" + std::to_string(s.version) + ";";
    auto compiled = Compile(graph, s, visual);
    if (!compiled.ok()) {
      skipped->push_back(compiled.status().message());
      continue;
    }
    by_skill[s.skill.empty() ? ontology::kDefaultSkill : s.skill].push_back(*std::move(compiled));
  }
  for (const auto& r : graph.relations()) fingerprint += "r" + std::to_string(r.id) + ";";
  for (auto& [name, model] : skills) model.expert = std::make_shared<const ExpertModel>();
  const bool cosine = options_.method.semantic == SemanticRelatedness::kCosine;
  for (auto& [name, list] : by_skill) {
    // The skill's expert threshold decides when its statements apply.
    KENNING_ASSIGN_OR_RETURN(
        ExpertModel m, ExpertModel::Build(cosine ? env_words_unit_ : env_words_raw_, visual.names(),
                                          std::move(list), snap.Policy(name).method));
    skills[name].expert = std::make_shared<const ExpertModel>(std::move(m));
  }
  *digest = std::to_string(statements.size()) + " statements, " +
            std::to_string(graph.relations().size()) + " relations @" +
            Sha256Hex(fingerprint).substr(0, 12);
  return skills;
}

Status CompetenceService::CheckFrame(const Frame& frame) const {
  return CheckFrameIn(frame, snapshot()->visual->dim());
}

StatusOr<Assessment> CompetenceService::Assess(const Frame& frame, const ontology::Actor& actor) {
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
  a.known_threshold = method.known_threshold;
  a.continue_threshold = ContinueThreshold(method);
  a.expert_threshold = method.expert_threshold;
  a.id = "a" + id_prefix_ + "-" + std::to_string(++assessments_);

  Vector g = visual.Features(frame.embedding);
  const SkillModel& model = snap->Skill(a.skill);
  const bool has_statements = model.expert->statement_count() > 0;
  VisualSpace::Distributions dist = visual.Distribute(g, has_statements);
  const std::vector<double>& n = dist.neighbourhood;
  a.known = AssessCaZero(*model.memory, g, n, snap->calibration.kernel_width, method);
  if (has_statements) a.expert = model.expert->Assess(dist.relatedness, 3, dist.membership);
  a.decision = Decide(a.known, a.expert);
  a.stop_hold = method.stop_hold;

  const std::string session = Key(a.skill, Key(a.robot, a.session));
  if (method.stop_hold > 0 && a.decision.action == Action::kAskHuman) {
    if (sessions_.LastAction(session) == Action::kRequestAssistance) {
      a.decision = HoldStop(a.decision, a.known, a.expert, method.known_threshold,
                            method.expert_threshold, method.stop_hold);
    }
  }
  Status write_status;
  if (a.decision.action == Action::kAskHuman && options_.raise_prompts) {
    a.prompt = AttachOrRaise(frame, a, g, n, actor, &write_status);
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

Status CompetenceService::ReloadKnowledge() {
  std::lock_guard<std::mutex> write_lock(write_mu_);
  std::shared_ptr<const ModelSnapshot> snap = snapshot();
  KENNING_ASSIGN_OR_RETURN(ontology::KnowledgeGraph graph, store_.LoadGraph());
  KENNING_ASSIGN_OR_RETURN(auto statements, store_.ListStatements({}));
  auto next = std::make_shared<ModelSnapshot>(*snap);
  KENNING_ASSIGN_OR_RETURN(next->policies, BuildPolicies());
  KENNING_ASSIGN_OR_RETURN(
      next->skills, BuildExperts(graph, statements, *next, next->skills, &next->versions.knowledge,
                                 &next->skipped_statements));
  Publish(std::move(next));
  return Status::Ok();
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

}  // namespace kenning
