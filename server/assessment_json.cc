#include "server/assessment_json.h"

#include "ontology/clock.h"
#include "reasoning/assessment_record.h"

namespace kenning::server {

using nlohmann::json;

json ToJson(const reasoning::Assessment& a, const std::string& time) {
  json alternatives = json::array();
  for (const reasoning::ExpertEvidence& e : a.expert.alternatives) {
    alternatives.push_back(reasoning::EvidenceJson(e, true));
  }
  json j = {{"id", a.id},
            {"robot", a.robot},
            {"skill", a.skill},
            {"session", a.session},
            {"time", time},
            {"known",
             {{"p", a.known.p_known},
              {"threshold", a.known_threshold},
              {"nearest", reasoning::NearestJson(a.known)}}},
            {"competence",
             {{"p", a.decision.competence},
              {"verdict", reasoning::VerdictName(a.decision.verdict)},
              {"source", a.decision.source},
              {"held", a.decision.held}}},
            {"expert",
             {{"p_incompetent", a.expert.p_incompetent},
              {"p_competent", a.expert.p_competent},
              {"applies", a.expert.applies},
              {"explanation", a.expert.has_statements
                                  ? reasoning::EvidenceJson(a.expert.explanation, true)
                                  : json(nullptr)},
              {"alternatives", alternatives}}},
            {"action", reasoning::ActionName(a.decision.action)},
            {"method", a.versions.method},
            {"versions", reasoning::VersionsJson(a.versions)}};
  if (a.prompt) {
    j["prompt"] = {{"id", a.prompt->id},
                   {"status", "pending"},
                   {"created", a.prompt->created},
                   {"timed_out", a.prompt->timed_out}};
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
