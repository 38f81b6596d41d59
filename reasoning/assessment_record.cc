#include "reasoning/assessment_record.h"

#include "base/sha256.h"
#include "ontology/json_mapping.h"

namespace kenning {

using nlohmann::json;

namespace {

std::string EmbeddingDigest(const Vector& embedding) {
  Sha256 h;
  h.Update(embedding.data(), static_cast<size_t>(embedding.size()) * sizeof(float));
  return HexEncode(h.Final());
}

json KnownPart(const Assessment& a) {
  const CaZeroResult& k = a.known;
  json nearest = nullptr;
  if (k.has_nearest) {
    nearest = {{"id", k.nearest_id},
               {"distance", k.distance},
               {"label", k.nearest_competent ? "competent" : "incompetent"}};
  }
  return {{"p", k.p_known},
          {"threshold", a.known_threshold},
          {"continue_threshold", a.continue_threshold},
          {"source", k.source},
          {"label", k.label},
          {"nearest", nearest},
          {"verdict", VerdictName(k.verdict)}};
}

json ExpertPart(const Assessment& a) {
  const ExpertResult& x = a.expert;
  json explanation = nullptr;
  if (x.has_statements) {
    const ExpertEvidence& e = x.explanation;
    explanation = {{"statement_id", e.statement_id},
                   {"statement", e.statement},
                   {"competent", e.competent},
                   {"environment", e.environment},
                   {"path", e.path},
                   {"rule", e.rule},
                   {"visual", e.visual},
                   {"semantic", e.semantic},
                   {"p", e.p}};
  }
  return {{"threshold", a.expert_threshold}, {"p_incompetent", x.p_incompetent},
          {"p_competent", x.p_competent},    {"applies", x.applies},
          {"competent", x.competent},        {"explanation", explanation}};
}

}  // namespace

json AssessmentRecord(const Frame& frame, const Assessment& a) {
  json prompt = nullptr;
  if (a.prompt) prompt = {{"id", a.prompt->id}, {"created", a.prompt->created}};
  return {{"inputs",
           {{"robot", a.robot},
            {"skill", a.skill},
            {"session", a.session},
            {"embedding",
             {{"dims", frame.embedding.size()}, {"sha256", EmbeddingDigest(frame.embedding)}}}}},
          {"outputs",
           {{"assessment", a.id},
            {"known", KnownPart(a)},
            {"expert", ExpertPart(a)},
            {"verdict", VerdictName(a.decision.verdict)},
            {"competence", a.decision.competence},
            {"source", a.decision.source},
            {"action", ActionName(a.decision.action)},
            {"prompt", prompt}}},
          {"method", a.versions.method},
          {"versions", VersionsJson(a.versions)}};
}

json VersionsJson(const Versions& v) {
  return {{"method", v.method},         {"vectors", v.vectors},         {"embedder", v.embedder},
          {"references", v.references}, {"calibration", v.calibration}, {"knowledge", v.knowledge}};
}

ontology::AuditEntry AssessmentAuditEntry(const Frame& frame, const Assessment& a,
                                          const ontology::Actor& actor, const std::string& time) {
  ontology::AuditEntry entry;
  entry.actor = actor.name;
  entry.role = actor.role;
  entry.action = "assess";
  entry.entity = "robot";
  entry.entity_id = a.robot;
  entry.time = time;
  entry.details_json = ontology::DumpJson(AssessmentRecord(frame, a));
  return entry;
}

}  // namespace kenning
