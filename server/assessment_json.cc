#include "server/assessment_json.h"

#include "ontology/clock.h"
#include "reasoning/assessment_record.h"

namespace kenning::server {

using nlohmann::json;

// Built by assignment, sub-objects moved in: nested initializer lists copy
// every level again (bench/decode_bench BM_AssessmentResponse).
json ToJson(const reasoning::Assessment& a, const std::string& time) {
  json known = json::object();
  known["p"] = a.known.p_known;
  known["threshold"] = a.known_threshold;
  known["nearest"] = reasoning::NearestJson(a.known);

  json competence = json::object();
  competence["p"] = a.decision.competence;
  competence["verdict"] = reasoning::VerdictName(a.decision.verdict);
  competence["source"] = a.decision.source;
  competence["held"] = a.decision.held;

  json alternatives = json::array();
  for (const reasoning::ExpertEvidence& e : a.expert.alternatives) {
    alternatives.push_back(reasoning::EvidenceJson(e, true));
  }
  json expert = json::object();
  expert["p_incompetent"] = a.expert.p_incompetent;
  expert["p_competent"] = a.expert.p_competent;
  expert["applies"] = a.expert.applies;
  expert["explanation"] =
      a.expert.has_statements ? reasoning::EvidenceJson(a.expert.explanation, true) : json(nullptr);
  expert["alternatives"] = std::move(alternatives);

  json j = json::object();
  j["id"] = a.id;
  j["robot"] = a.robot;
  j["skill"] = a.skill;
  j["session"] = a.session;
  j["time"] = time;
  j["known"] = std::move(known);
  j["competence"] = std::move(competence);
  j["expert"] = std::move(expert);
  j["action"] = reasoning::ActionName(a.decision.action);
  j["method"] = a.versions.method;
  j["versions"] = reasoning::VersionsJson(a.versions);
  if (a.prompt) {
    json prompt = json::object();
    prompt["id"] = a.prompt->id;
    prompt["status"] = "pending";
    prompt["created"] = a.prompt->created;
    prompt["timed_out"] = a.prompt->timed_out;
    j["prompt"] = std::move(prompt);
  }
  return j;
}

TimelinePoint ToPoint(const reasoning::Assessment& a, const std::string& time) {
  TimelinePoint p;
  p.time = time;
  p.assessment_id = a.id;
  p.skill = a.skill;
  p.session = a.session;
  p.p_known = a.known.p_known;
  p.competence = a.decision.competence;
  p.verdict = reasoning::VerdictName(a.decision.verdict);
  p.action = reasoning::ActionName(a.decision.action);
  p.source = a.decision.source;
  if (a.prompt) {
    p.prompt_id = a.prompt->id;
    p.prompt_created = a.prompt->created;
  }
  return p;
}

json ToJson(const TimelinePoint& p) {
  return {{"seq", p.seq},
          {"time", p.time},
          {"kind", p.kind},
          {"assessment_id", p.assessment_id},
          {"skill", p.skill},
          {"session", p.session},
          {"p_known", p.p_known},
          {"competence", p.competence},
          {"verdict", p.verdict},
          {"action", p.action},
          {"source", p.source},
          {"prompt_id", p.prompt_id ? json(*p.prompt_id) : json(nullptr)},
          {"asked", p.prompt_created},
          {"answer", p.answer ? json(*p.answer) : json(nullptr)}};
}

json PromptJson(const ontology::FeedbackPrompt& p, const json& assessment,
                const std::optional<reasoning::PromptDeadline>& deadline, int64_t now_ms) {
  json answer = nullptr;
  if (p.answer) {
    answer = {{"competent", *p.answer},
              {"comment", p.comment},
              {"by", p.answered_by},
              {"at", p.answered_at}};
  }
  const std::string id = std::to_string(p.id);
  return {{"id", p.id},
          {"status", ontology::PromptStatusName(p.status)},
          {"robot", p.robot},
          {"skill", p.skill},
          {"session", p.session},
          {"created_at", p.created_at},
          {"p_known", p.p_known},
          {"frame_url", "/v1/prompts/" + id + "/frame"},
          {"assessment", assessment},
          {"answer", answer},
          {"deadline", deadline ? json(ontology::FormatUtcMillis(deadline->at_ms)) : json(nullptr)},
          {"timed_out", deadline && now_ms >= deadline->at_ms},
          {"fallback",
           deadline ? json(ontology::FallbackActionName(deadline->fallback)) : json(nullptr)}};
}

}  // namespace kenning::server
