#include "reasoning/answer_recorder.h"

#include <algorithm>
#include <deque>
#include <map>
#include <optional>
#include <utility>

#include "ontology/skill.h"
#include "reasoning/competence_service_internal.h"

namespace kenning::reasoning {
namespace {

using service_internal::SessionKey;
using service_internal::SkillOf;
using service_internal::ToVector;

// How many of the frames kept from one answer a new frame is compared with
// (MethodConfig::merge_fraction): a camera's frames are near their
// predecessors, and the window bounds the cost of a long, varied wait.
constexpr size_t kMergeWindow = 32;

}  // namespace

std::vector<ontology::ExperienceDraft> AnswerRecorder::PropagationDrafts(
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
        sessions_.LastEndpoint(SessionKey(p.skill, p.robot, session));
    std::vector<search::Vector> g;
    for (const ontology::Observation* o : frames)
      g.push_back(visual.Features(ToVector(o->embedding)));
    const std::vector<std::optional<bool>> labels =
        Propagate(g, previous, answer, kernel_width, snap.Policy(p.skill).method.known_threshold);
    // The answered frame and the last frames kept, with their labels: a frame
    // is merged only into one of the same label.
    std::deque<std::pair<const search::Vector*, bool>> kept;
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
      d.embedder = embedder_;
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

StatusOr<AnswerOutcome> AnswerRecorder::Answer(int64_t prompt_id, bool competent,
                                               const std::string& comment,
                                               const ontology::Actor& actor) {
  std::unique_lock<std::mutex> write_lock = models_.LockWriters();
  KENNING_ASSIGN_OR_RETURN(const ontology::FeedbackPrompt pending, store_.GetPrompt(prompt_id));
  std::shared_ptr<const ModelSnapshot> snap = models_.current();
  const VisualSpace& visual = *snap->visual;
  const std::string skill = SkillOf(pending);
  // Closed first: once no frame can join it, every frame that did is stored.
  std::optional<OpenPrompts::Prompt> closed = open_.Close(skill, pending.robot, prompt_id);
  const bool usable = static_cast<int>(pending.embedding.size()) == visual.dim();
  const Endpoint answer{usable ? visual.Features(ToVector(pending.embedding)) : search::Vector(),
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
      open_.Add(skill, pending.robot, *std::move(closed));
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
    models_.PublishMemory(std::move(next), skill);
    sessions_.SetEndpoint(SessionKey(skill, out.prompt.robot, out.prompt.session), answer);
  }
  return out;
}

StatusOr<RetractOutcome> AnswerRecorder::Retract(int64_t prompt_id, const std::string& reason,
                                                 const ontology::Actor& actor) {
  std::unique_lock<std::mutex> write_lock = models_.LockWriters();
  KENNING_ASSIGN_OR_RETURN(ontology::RetractedAnswer r,
                           store_.RetractAnswer(prompt_id, reason, actor));
  RetractOutcome out;
  out.prompt = r.prompt;
  out.competent = r.before.answer.value_or(false);
  out.retracted = static_cast<int64_t>(r.retracted.size());
  out.rejoined = r.rejoined;
  std::shared_ptr<const ModelSnapshot> snap = models_.current();
  const VisualSpace& visual = *snap->visual;
  const std::string skill = SkillOf(r.prompt);
  // Memory keeps no raw vectors: the skill's memory is rebuilt from the
  // store, which no longer counts the retracted experiences.
  KENNING_ASSIGN_OR_RETURN(Memory memory, models_.MemoryFromStore(visual, skill));
  auto next = std::make_shared<ModelSnapshot>(*snap);
  next->skills[skill].memory = std::make_shared<const Memory>(std::move(memory));
  models_.PublishMemory(std::move(next), skill);
  sessions_.Forget(SessionKey(skill, r.prompt.robot, r.prompt.session));
  if (auto open = OpenPrompts::FromStored(visual, r.prompt)) {
    open_.Add(skill, r.prompt.robot, *std::move(open));
  }
  return out;
}

}  // namespace kenning::reasoning
