// POST /v1/assess and /v1/assess/batch: thin handlers over CompetenceService.
#include <optional>

#include "ontology/clock.h"
#include "ontology/json_mapping.h"
#include "ontology/skill.h"
#include "reasoning/assessment_record.h"
#include "server/api.h"
#include "server/assessment_json.h"
#include "server/frame_decoder.h"
#include "server/json_body.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

// A robot token assesses only as its own robot.
void CheckRobot(const reasoning::Frame& frame, const RequestContext& ctx,
                const std::string& field) {
  if (ctx.role == kRobot && frame.robot != ctx.actor.name) {
    throw Problem(403, "forbidden",
                  "a robot token may assess only as its own robot ('" + ctx.actor.name + "')",
                  field);
  }
}

// A frame is assessed for a skill that exists: one an expert created, or
// kDefaultSkill when it names none (every store has it).
void CheckSkill(const reasoning::Frame& frame, ApiState& state, const std::string& field) {
  const std::string name = frame.skill.empty() ? ontology::kDefaultSkill : frame.skill;
  if (state.deps.service->snapshot()->skills.contains(name)) return;  // the model knows it
  auto skill = state.deps.store->GetSkill(name);
  if (skill.ok()) return;
  if (skill.status().code() != StatusCode::kNotFound) Check(skill.status(), field);
  throw Problem(404, "not-found",
                "no skill named '" + name + "'; an expert creates it with POST /v1/skills " +
                    ontology::DumpJson({{"name", name}}) +
                    ", or send no 'skill' to assess for the default skill",
                field);
}

// Both checks, for every frame of a request before any image is decoded.
FrameAdmission Admission(const RequestContext& ctx, ApiState& state) {
  return [&ctx, &state](const reasoning::Frame& frame, const std::string& at) {
    CheckRobot(frame, ctx, at + "robot");
    CheckSkill(frame, state, at + "skill");
  };
}

// What the client asked of the assessments' audit rows and of the
// observations of frames that join a prompt: "queued" (the default:
// answered at once, the audit rows written with the batcher's next group,
// within its interval, the observations with the store's next group of
// writes) or "written" (answered once both are committed: group commits,
// server/audit_batcher.h, SqlStore). Read before anything is assessed.
bool WaitForAudit(const RequestContext& ctx) {
  const std::string mode = ctx.http.Query("audit").value_or("queued");
  if (mode == "queued") return false;
  if (mode == "written") return true;
  throw Problem(400, "invalid-input",
                "query 'audit' is '" + mode + "'; use 'queued' (the default) or 'written'",
                "audit");
}

// Waits for the rows when asked to; what the response says of them.
std::string Recorded(ApiState& state, const std::vector<AuditBatcher::Ticket>& audit, bool wait) {
  if (!wait) return "queued";
  Check(state.audit->WaitWritten(audit));
  return "written";
}

// Assesses one frame and tells everyone who follows: the audit batch (the
// row's ticket into `audit`), the robot's timeline, the event stream (and the
// inbox when it asked).
json AssessOne(const reasoning::Frame& frame, const RequestContext& ctx, ApiState& state,
               std::vector<AuditBatcher::Ticket>* audit) {
  std::optional<FifoGate::Pass> pass;  // held while the assessment computes
  if (state.assess_gate) pass.emplace(*state.assess_gate);
  auto a = state.deps.service->Assess(frame, ctx.actor, [&] { pass.reset(); });
  pass.reset();
  Check(a.status(), "embedding");
  const std::string time = ontology::FormatUtcMillis(ontology::NowUnixMillis());
  json j = ToJson(*a, time);

  // the response's time, however late the row is written
  audit->push_back(state.audit->Add(reasoning::AssessmentAuditEntry(frame, *a, ctx.actor, time)));

  TimelinePoint point = ToPoint(*a, time);
  json point_json = ToJson(point);
  state.robots.AddAssessment(frame.robot, point, frame.embedding, frame.thumbnail);
  state.events.Publish("assessment",
                       ontology::DumpJson({{"robot", frame.robot}, {"point", point_json}}),
                       frame.robot);
  if (a->prompt && a->prompt->created) {
    ontology::FeedbackPrompt p;
    p.id = a->prompt->id;
    p.robot = a->robot;
    p.skill = a->skill;
    p.session = a->session;
    p.p_known = a->known.p_known;
    p.created_at = time;
    state.RememberPrompt(p.id, j);
    state.events.Publish("prompt.raised", ontology::DumpJson(state.PromptView(p)), frame.robot);
  }
  return j;
}

}  // namespace

std::vector<Route> AssessRoutes(ApiState& state) {
  return {
      {"POST", "/v1/assess", kRobot,
       [&state](RequestContext& ctx) {
         const bool wait = WaitForAudit(ctx);
         std::vector<reasoning::Frame> frames =
             DecodeFrames(ctx.http, ctx, state, false, Admission(ctx, state));
         frames.front().queue_observation = !wait;
         std::vector<AuditBatcher::Ticket> audit;
         json j = AssessOne(frames.front(), ctx, state, &audit);
         j["audit"] = Recorded(state, audit, wait);
         return JsonResponse(j);
       }},
      {"POST", "/v1/assess/batch", kRobot,
       [&state](RequestContext& ctx) {
         const bool wait = WaitForAudit(ctx);
         std::vector<reasoning::Frame> frames =
             DecodeFrames(ctx.http, ctx, state, true, Admission(ctx, state));
         // Every frame is checked before any is assessed: a refused batch
         // records nothing, so the robot can fix it and send it again whole.
         for (size_t i = 0; i < frames.size(); ++i) {
           frames[i].queue_observation = !wait;
           const Status checked = state.deps.service->CheckFrame(frames[i]);
           if (!checked.ok()) {
             throw InBatch(i, Problem(400, "invalid-input", checked.message(),
                                      frames[i].robot.empty() ? "robot" : "embedding"));
           }
         }
         json out = json::array();
         std::vector<AuditBatcher::Ticket> audit;
         for (const reasoning::Frame& f : frames) out.push_back(AssessOne(f, ctx, state, &audit));
         const std::string recorded = Recorded(state, audit, wait);  // one group commit
         for (json& a : out) a["audit"] = recorded;
         return JsonResponse({{"assessments", out}});
       }},
  };
}

}  // namespace kenning::server
