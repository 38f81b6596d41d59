// CompetenceService: feedback prompts — raising and joining them, answering
// them, and propagating an answer to the frames that joined its prompt.
#include <algorithm>
#include <deque>
#include <map>
#include <utility>
#include <vector>

#include "ontology/clock.h"
#include "ontology/skill.h"
#include "reasoning/competence_service.h"
#include "reasoning/competence_service_internal.h"

namespace kenning {

using service_internal::Key;
using service_internal::ToFloats;
using service_internal::ToVector;

namespace {
// When a prompt was raised (its created_at, which the store always writes
// readable); were it unreadable, the prompt counts as raised now rather
// than as timed out.
int64_t CreatedMillis(const std::string& created_at) {
  auto ms = ontology::ParseUtcMillis(created_at);
  return ms.ok() ? *ms : ontology::NowUnixMillis();
}
}  // namespace

double CompetenceService::Closeness(const ModelSnapshot& snap, const MethodConfig& method,
                                    const Vector& g, const std::vector<double>& n,
                                    const OpenPrompt& p) {
  // The same test as a memory of the prompt's frame alone: CA-zero's kernel
  // or (default method) environment overlap.
  return AssessCaZero(p.frame, g, n, snap.calibration.kernel_width, method).p_known;
}

CompetenceService::OpenPrompt CompetenceService::MakeOpenPrompt(const VisualSpace& visual,
                                                                int64_t id, std::string session,
                                                                const Vector& g,
                                                                const std::vector<double>& n,
                                                                int64_t created_ms) {
  return {id, std::move(session), Memory().WithFeatures(visual, {id, false}, g, n), created_ms};
}

std::optional<CompetenceService::OpenPrompt> CompetenceService::StoredOpenPrompt(
    const VisualSpace& visual, const ontology::FeedbackPrompt& p) {
  if (static_cast<int>(p.embedding.size()) != visual.dim()) return std::nullopt;
  Vector g = visual.Features(ToVector(p.embedding));
  return MakeOpenPrompt(visual, p.id, p.session, g, visual.Neighbourhood(g),
                        CreatedMillis(p.created_at));
}

std::optional<PromptRef> CompetenceService::AttachOrRaise(const Frame& frame, const Assessment& a,
                                                          const Vector& g,
                                                          const std::vector<double>& n,
                                                          const ontology::Actor& actor,
                                                          Status* status) {
  std::shared_ptr<const ModelSnapshot> snap = snapshot();
  const SkillPolicy& policy = snap->Policy(a.skill);
  std::lock_guard<std::mutex> lock(open_mu_);
  std::vector<OpenPrompt>& open = open_[Key(a.skill, frame.robot)];
  const OpenPrompt* joined = nullptr;
  double best = policy.method.known_threshold;
  for (const OpenPrompt& p : open) {
    const double closeness = Closeness(*snap, policy.method, g, n, p);
    if (closeness < best) continue;
    if (joined == nullptr || closeness > best || p.id < joined->id) {
      joined = &p;
      best = closeness;
    }
  }
  if (joined != nullptr) {
    ontology::ObservationDraft obs{
        frame.robot,       frame.session, a.skill,   ToFloats(frame.embedding),
        options_.embedder, a.id,          joined->id};
    auto added = store_.AddObservation(obs, actor);
    if (!added.ok()) *status = added.status();
    const bool timed_out =
        policy.prompt_timeout_ms > 0 &&
        ontology::NowUnixMillis() >= joined->created_ms + policy.prompt_timeout_ms;
    return PromptRef{joined->id, false, timed_out};
  }
  ontology::PromptDraft draft;
  draft.robot = frame.robot;
  draft.skill = a.skill;
  draft.session = frame.session;
  draft.thumbnail_jpeg = frame.thumbnail_jpeg;
  draft.embedding = ToFloats(frame.embedding);
  draft.embedder = options_.embedder;
  draft.p_known = a.known.p_known;
  draft.context_json = frame.context_json.empty() ? "{}" : frame.context_json;
  auto prompt = store_.CreatePrompt(draft, actor);
  if (!prompt.ok()) {
    *status = prompt.status();
    return std::nullopt;
  }
  open.push_back(MakeOpenPrompt(*snap->visual, prompt->id, frame.session, g, n,
                                CreatedMillis(prompt->created_at)));
  return PromptRef{prompt->id, true};
}

namespace {
// How many of the frames kept from one answer a new frame is compared with
// (MethodConfig::merge_fraction): a camera's frames are near their
// predecessors, and the window bounds the cost of a long, varied wait.
constexpr size_t kMergeWindow = 32;
}  // namespace

std::vector<ontology::ExperienceDraft> CompetenceService::PropagationDrafts(
    const ModelSnapshot& snap, const ontology::FeedbackPrompt& p, const Endpoint& answer,
    const std::vector<ontology::Observation>& observations) const {
  const VisualSpace& visual = *snap.visual;
  const double kernel_width = snap.calibration.kernel_width;
  // Frames that add nothing (MethodConfig::merge_fraction) are not stored.
  const double merge_distance = snap.method.merge_fraction * kernel_width;
  const double merge2 = merge_distance * merge_distance;
  // Each session's frames lie between its previous endpoint and the answer.
  std::map<std::string, std::vector<const ontology::Observation*>> by_session;
  for (const ontology::Observation& o : observations) {
    if (static_cast<int>(o.embedding.size()) == visual.dim()) by_session[o.session].push_back(&o);
  }
  std::vector<ontology::ExperienceDraft> drafts;
  for (const auto& [session, frames] : by_session) {
    const std::optional<Endpoint> previous =
        sessions_.LastEndpoint(Key(p.skill, Key(p.robot, session)));
    std::vector<Vector> g;
    for (const ontology::Observation* o : frames)
      g.push_back(visual.Features(ToVector(o->embedding)));
    const std::vector<std::optional<bool>> labels =
        Propagate(g, previous, answer, kernel_width, snap.Policy(p.skill).method.known_threshold);
    // The answered frame and the last frames kept, with their labels: a frame
    // is merged only into one of the same label.
    std::deque<std::pair<const Vector*, bool>> kept;
    if (answer.g.size() > 0) kept.emplace_back(&answer.g, answer.competent);
    for (size_t i = 0; i < frames.size(); ++i) {
      if (!labels[i].has_value()) continue;
      if (merge2 > 0) {
        const bool near = std::any_of(kept.begin(), kept.end(), [&](const auto& k) {
          return k.second == *labels[i] && (*k.first - g[i]).squaredNorm() < merge2;
        });
        if (near) continue;
        kept.emplace_back(&g[i], *labels[i]);
        if (kept.size() > kMergeWindow) kept.pop_front();
      }
      ontology::ExperienceDraft d;
      d.skill = p.skill;
      d.embedding = frames[i]->embedding;
      d.embedder = options_.embedder;
      d.competent = *labels[i];
      d.source = ontology::ExperienceSource::kPropagated;
      d.prompt_id = p.id;
      d.batch = "prompt-" + std::to_string(p.id);
      d.robot = frames[i]->robot;
      d.session = frames[i]->session;
      drafts.push_back(std::move(d));
    }
  }
  return drafts;
}

void CompetenceService::Reopen(const std::string& key, OpenPrompt prompt) {
  std::lock_guard<std::mutex> lock(open_mu_);
  open_[key].push_back(std::move(prompt));
}

StatusOr<AnswerOutcome> CompetenceService::Answer(int64_t prompt_id, bool competent,
                                                  const std::string& comment,
                                                  const ontology::Actor& actor) {
  std::lock_guard<std::mutex> write_lock(write_mu_);
  KENNING_ASSIGN_OR_RETURN(const ontology::FeedbackPrompt pending, store_.GetPrompt(prompt_id));
  std::shared_ptr<const ModelSnapshot> snap = snapshot();
  const VisualSpace& visual = *snap->visual;
  const std::string skill = pending.skill.empty() ? ontology::kDefaultSkill : pending.skill;
  // Closed first: once no frame can join it, every frame that did is stored.
  const std::string open_key = Key(skill, pending.robot);
  std::optional<OpenPrompt> closed;
  {
    std::lock_guard<std::mutex> lock(open_mu_);
    std::vector<OpenPrompt>& open = open_[open_key];
    auto it = std::find_if(open.begin(), open.end(),
                           [&](const OpenPrompt& o) { return o.id == prompt_id; });
    if (it != open.end()) {
      closed = std::move(*it);
      open.erase(it);
    }
  }
  const bool usable = static_cast<int>(pending.embedding.size()) == visual.dim();
  const Endpoint answer{usable ? visual.Features(ToVector(pending.embedding)) : Vector(),
                        competent};
  std::vector<ontology::ExperienceDraft> drafts;  // as the transaction stored them
  auto propagate = [&](const ontology::FeedbackPrompt& p,
                       const std::vector<ontology::Observation>& observations)
      -> StatusOr<std::vector<ontology::ExperienceDraft>> {
    if (!usable) return std::vector<ontology::ExperienceDraft>();
    drafts = PropagationDrafts(*snap, p, answer, observations);
    return drafts;
  };
  auto answered = store_.AnswerPrompt(prompt_id, {competent, comment}, propagate, actor);
  if (!answered.ok()) {
    const StatusCode code = answered.status().code();
    if (closed && code != StatusCode::kConflict && code != StatusCode::kNotFound) {
      Reopen(open_key, *std::move(closed));
    }
    return answered.status();
  }

  AnswerOutcome out;
  out.prompt = answered->prompt;
  out.propagated = static_cast<int64_t>(answered->propagated.size());
  std::vector<Experience> learned;
  if (usable && out.prompt.experience_id) {
    learned.push_back({*out.prompt.experience_id, competent, ExperienceSource::kHuman,
                       ToVector(out.prompt.embedding)});
    for (size_t i = 0; i < answered->propagated.size(); ++i) {
      learned.push_back({answered->propagated[i], drafts[i].competent,
                         ExperienceSource::kPropagated, ToVector(drafts[i].embedding)});
    }
  }
  if (!learned.empty()) {
    KENNING_ASSIGN_OR_RETURN(Memory memory, snap->Skill(skill).memory->With(visual, learned));
    auto next = std::make_shared<ModelSnapshot>(*snap);
    next->skills[skill].memory = std::make_shared<const Memory>(std::move(memory));
    Publish(next);
    ScheduleIndexing(*next, skill);
    sessions_.SetEndpoint(Key(skill, Key(out.prompt.robot, out.prompt.session)), answer);
  }
  return out;
}

StatusOr<RetractOutcome> CompetenceService::Retract(int64_t prompt_id, const std::string& reason,
                                                    const ontology::Actor& actor) {
  std::lock_guard<std::mutex> write_lock(write_mu_);
  KENNING_ASSIGN_OR_RETURN(ontology::RetractedAnswer r,
                           store_.RetractAnswer(prompt_id, reason, actor));
  RetractOutcome out;
  out.prompt = r.prompt;
  out.competent = r.before.answer.value_or(false);
  out.retracted = static_cast<int64_t>(r.retracted.size());
  out.rejoined = r.rejoined;
  std::shared_ptr<const ModelSnapshot> snap = snapshot();
  const VisualSpace& visual = *snap->visual;
  const std::string skill = r.prompt.skill.empty() ? ontology::kDefaultSkill : r.prompt.skill;
  // Memory keeps no raw vectors: the skill's memory is rebuilt from the
  // store, which no longer counts the retracted experiences.
  KENNING_ASSIGN_OR_RETURN(Memory memory, MemoryFromStore(visual, skill));
  auto next = std::make_shared<ModelSnapshot>(*snap);
  next->skills[skill].memory = std::make_shared<const Memory>(std::move(memory));
  Publish(next);
  ScheduleIndexing(*next, skill);
  sessions_.Forget(Key(skill, Key(r.prompt.robot, r.prompt.session)));
  if (auto open = StoredOpenPrompt(visual, r.prompt)) Reopen(Key(skill, r.prompt.robot), *open);
  return out;
}

size_t CompetenceService::session_count() const { return sessions_.size(); }

}  // namespace kenning
