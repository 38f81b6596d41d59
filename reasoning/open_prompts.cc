#include "reasoning/open_prompts.h"

#include <algorithm>
#include <utility>

#include "ontology/clock.h"
#include "reasoning/ca_zero.h"
#include "reasoning/competence_service_internal.h"

namespace kenning::reasoning {
namespace {

using service_internal::Key;

// When a prompt was raised (its created_at, which the store always writes
// readable); were it unreadable, the prompt counts as raised now rather
// than as timed out.
int64_t CreatedMillis(const std::string& created_at) {
  auto ms = ontology::ParseUtcMillis(created_at);
  return ms.ok() ? *ms : ontology::NowUnixMillis();
}

OpenPrompts::Prompt MakePrompt(const VisualSpace& visual, int64_t id, std::string session,
                               const search::Vector& g, const std::vector<double>& n,
                               const std::string& created_at) {
  return {id, std::move(session), Memory().WithFeatures(visual, {id, false}, g, n),
          CreatedMillis(created_at)};
}

}  // namespace

std::optional<OpenPrompts::Prompt> OpenPrompts::FromStored(const VisualSpace& visual,
                                                           const ontology::FeedbackPrompt& p) {
  if (static_cast<int>(p.embedding.size()) != visual.dim()) return std::nullopt;
  search::Vector g = visual.Features(service_internal::ToVector(p.embedding));
  return MakePrompt(visual, p.id, p.session, g, visual.Neighbourhood(g), p.created_at);
}

OpenPrompts::Open& OpenPrompts::Of(const std::string& skill, const std::string& robot) {
  std::lock_guard<std::mutex> lock(mu_);
  std::unique_ptr<Open>& entry = open_[Key(skill, robot)];
  if (entry == nullptr) entry = std::make_unique<Open>();
  return *entry;
}

void OpenPrompts::Add(const std::string& skill, const std::string& robot, Prompt prompt) {
  Open& of = Of(skill, robot);
  std::lock_guard<std::mutex> lock(of.mu);
  std::vector<Prompt>& open = of.prompts;
  auto at = std::lower_bound(open.begin(), open.end(), prompt.id,
                             [](const Prompt& o, int64_t id) { return o.id < id; });
  if (at != open.end() && at->id == prompt.id) return;  // open already
  open.insert(at, std::move(prompt));
}

std::optional<PromptRef> OpenPrompts::JoinOrRaise(const ModelSnapshot& snap,
                                                  const std::string& skill,
                                                  const std::string& robot, const search::Vector& g,
                                                  const std::vector<double>& n, const Join& join,
                                                  const Raise& raise, Status* status) {
  const SkillPolicy& policy = snap.Policy(skill);
  Open& of = Of(skill, robot);
  std::lock_guard<std::mutex> lock(of.mu);
  std::vector<Prompt>& open = of.prompts;
  while (true) {
    auto joined = open.end();
    double best = policy.method.known_threshold;
    for (auto p = open.begin(); p != open.end(); ++p) {
      // The same test as a memory of the prompt's frame alone: CA-zero's
      // kernel or (default method) environment overlap.
      const double closeness =
          AssessCaZeroRule(p->frame, g, n, snap.calibration.kernel_width, policy.method).p_known;
      if (closeness < best) continue;
      if (joined == open.end() || closeness > best || p->id < joined->id) {
        joined = p;
        best = closeness;
      }
    }
    if (joined == open.end()) break;
    Status added = join(joined->id);
    const StatusCode code = added.code();
    if (code == StatusCode::kFailedPrecondition || code == StatusCode::kNotFound) {
      // Answered through another replica sharing the store, which this one
      // has not heard of yet: no frame joins it any more.
      open.erase(joined);
      continue;
    }
    if (!added.ok()) *status = added;
    const bool timed_out =
        policy.prompt_timeout_ms > 0 &&
        ontology::NowUnixMillis() >= joined->created_ms + policy.prompt_timeout_ms;
    return PromptRef{joined->id, false, timed_out};
  }
  StatusOr<ontology::FeedbackPrompt> prompt = raise();
  if (!prompt.ok()) {
    *status = prompt.status();
    return std::nullopt;
  }
  open.push_back(MakePrompt(*snap.visual, prompt->id, prompt->session, g, n, prompt->created_at));
  return PromptRef{prompt->id, true};
}

std::optional<OpenPrompts::Prompt> OpenPrompts::Close(const std::string& skill,
                                                      const std::string& robot, int64_t id) {
  Open& of = Of(skill, robot);
  std::lock_guard<std::mutex> lock(of.mu);
  std::vector<Prompt>& open = of.prompts;
  auto it = std::find_if(open.begin(), open.end(), [&](const Prompt& o) { return o.id == id; });
  if (it == open.end()) return std::nullopt;
  Prompt closed = std::move(*it);
  open.erase(it);
  return closed;
}

}  // namespace kenning::reasoning
