// Feedback prompts: list, read (and wait for the answer), the frame, answer,
// retract an answer.
#include <chrono>

#include "ontology/clock.h"
#include "ontology/json_mapping.h"
#include "server/api.h"
#include "server/assessment_json.h"
#include "server/json_body.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

// A robot sees only its own prompts; to it, another robot's prompt does not
// exist (404, so ids do not leak who else is asking).
ontology::FeedbackPrompt ReadPrompt(const RequestContext& ctx, ApiState& state) {
  const int64_t id = ctx.Id("id", "prompt");
  auto p = state.deps.store->GetPrompt(id);
  Check(p.status());
  if (ctx.role == kRobot && p->robot != ctx.actor.name) {
    throw Problem(404, "not-found", "no prompt " + std::to_string(id));
  }
  return *std::move(p);
}

// The prompt as JSON, read again from the store (a long-poll's answer); the
// last state read when the store fails meanwhile.
json PromptNow(ApiState& state, const ontology::FeedbackPrompt& last) {
  auto p = state.deps.store->GetPrompt(last.id);
  const ontology::FeedbackPrompt& now = p.ok() ? *p : last;
  return state.PromptView(now);
}

// GET /v1/prompts/{id}?wait=N: answers at once unless the prompt is pending,
// not timed out, and N > 0; then it streams the prompt when it is answered,
// it times out (its skill's prompt_timeout_s: the robot is told the
// fallback), N seconds pass, the server stops, or the client leaves (checked
// every second), whichever comes first. The wait holds a connection thread,
// so it holds a lease of the wait budget too.
HttpResponse GetPrompt(RequestContext& ctx, ApiState& state) {
  ontology::FeedbackPrompt p = ReadPrompt(ctx, state);
  const int64_t wait_s = QueryInt(ctx.http, "wait", 0, 0, state.deps.limits.max_wait_s);
  json at_once = state.PromptView(p);
  if (wait_s == 0 || p.status != ontology::PromptStatus::kPending || at_once["timed_out"] == true) {
    return JsonResponse(at_once);
  }
  std::shared_ptr<WaitBudget::Lease> lease = state.LeaseWait(ctx);
  auto deadline = PromptWatch::Clock::now() + std::chrono::seconds(wait_s);
  if (auto timeout = state.deps.service->Deadline(p)) {
    const auto left = std::chrono::milliseconds(timeout->at_ms - ontology::NowUnixMillis());
    deadline = std::min(deadline, PromptWatch::Clock::now() + left);
  }
  std::shared_ptr<PromptWatch::Ticket> ticket = state.prompt_watch.Watch(p.id);
  HttpResponse r;
  r.stream = [&state, p, deadline, lease, ticket](StreamSink& sink) {
    json now = PromptNow(state, p);  // after the ticket: no answer is missed
    while (now["status"] == "pending" && !state.prompt_watch.closed() && sink.Alive()) {
      const auto at = PromptWatch::Clock::now();
      if (at >= deadline) {
        now = PromptNow(state, p);  // says timed_out when that ended the wait
        break;
      }
      if (state.prompt_watch.Wait(*ticket, std::min(deadline, at + std::chrono::seconds(1)))) {
        now = PromptNow(state, p);
      }
    }
    if (sink.Alive()) sink.Write(ontology::DumpJson(now));
  };
  return r;
}

}  // namespace

std::vector<Route> PromptRoutes(ApiState& state) {
  return {
      {"GET", "/v1/prompts", kRobot | kExpert | kAuditor,
       [&state](RequestContext& ctx) {
         ontology::PromptFilter filter;
         if (auto s = ctx.http.Query("status")) {
           auto status = ontology::ParsePromptStatus(*s);
           Check(status.status(), "status");
           filter.status = *status;
         }
         filter.robot = ctx.http.Query("robot").value_or("");
         filter.skill = ctx.http.Query("skill").value_or("");
         if (ctx.role == kRobot) filter.robot = ctx.actor.name;
         filter.limit = QueryInt(ctx.http, "limit", 100, 1, 1000);
         auto prompts = state.deps.store->ListPrompts(filter);
         Check(prompts.status());
         json out = json::array();
         for (const auto& p : *prompts) out.push_back(state.PromptView(p));
         return JsonResponse({{"prompts", out}});
       }},
      {"GET", "/v1/prompts/{id}", kRobot | kExpert | kAuditor,
       [&state](RequestContext& ctx) { return GetPrompt(ctx, state); }},
      {"GET", "/v1/prompts/{id}/frame", kRobot | kExpert | kAuditor,
       [&state](RequestContext& ctx) {
         ontology::FeedbackPrompt p = ReadPrompt(ctx, state);
         if (p.thumbnail_jpeg.empty()) {
           throw Problem(404, "not-found",
                         "prompt " + std::to_string(p.id) +
                             " has no frame image (the robot sent an embedding)");
         }
         return HttpResponse::Text(200, "image/jpeg", p.thumbnail_jpeg);
       }},
      {"POST", "/v1/prompts/{id}/answer", kExpert,
       [&state](RequestContext& ctx) {
         const int64_t id = ctx.Id("id", "prompt");
         json body = ParseJsonObject(ctx.http);
         const bool competent = RequiredBool(body, "competent");
         const std::string comment = OptionalString(body, "comment").value_or("");
         if (comment.size() > 4000) {
           throw Problem(400, "invalid-input", "field 'comment' is longer than 4000 bytes",
                         "comment");
         }
         auto outcome = state.deps.service->Answer(id, competent, comment, ctx.actor);
         Check(outcome.status());
         const ontology::FeedbackPrompt& p = outcome->prompt;
         state.robots.AddAnswer(p.robot, p.id, competent,
                                ontology::FormatUtcMillis(ontology::NowUnixMillis()));
         json j = {{"prompt", state.PromptView(p)}, {"propagated", outcome->propagated}};
         state.ForgetPrompt(p.id);
         state.events.Publish("prompt.answered", ontology::DumpJson(j), p.robot);
         state.prompt_watch.Notify(p.id);
         return JsonResponse(j);
       }},
      {"POST", "/v1/prompts/{id}/retract", kExpert,
       [&state](RequestContext& ctx) {
         const int64_t id = ctx.Id("id", "prompt");
         json body = ctx.http.body.empty() ? json::object() : ParseJsonObject(ctx.http);
         const std::string reason = OptionalString(body, "reason").value_or("");
         if (reason.size() > 4000) {
           throw Problem(400, "invalid-input", "field 'reason' is longer than 4000 bytes",
                         "reason");
         }
         auto outcome = state.deps.service->Retract(id, reason, ctx.actor);
         Check(outcome.status());
         const ontology::FeedbackPrompt& p = outcome->prompt;
         state.robots.AddRetraction(p.robot, p.id, outcome->competent,
                                    ontology::FormatUtcMillis(ontology::NowUnixMillis()));
         json j = {{"prompt", state.PromptView(p)},
                   {"retracted", outcome->retracted},
                   {"rejoined", outcome->rejoined}};
         state.events.Publish("prompt.retracted", ontology::DumpJson(j), p.robot);
         return JsonResponse(j);
       }},
  };
}

}  // namespace kenning::server
