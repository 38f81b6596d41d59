#include "reasoning/assessment_record.h"

#include "base/sha256.h"
#include "ontology/change_feed.h"
#include "ontology/json_mapping.h"

namespace kenning::reasoning {

using nlohmann::json;

namespace {

std::string EmbeddingDigest(const search::Vector& embedding) {
  Sha256 h;
  h.Update(embedding.data(), static_cast<size_t>(embedding.size()) * sizeof(float));
  return HexEncode(h.Final());
}

// The record is built by assignment, sub-objects moved in: nlohmann's nested
// initializer lists copy every level again (bench/decode_bench
// BM_AssessmentAuditRow measures the whole row).
json KnownPart(const Assessment& a) {
  const CaZeroResult& k = a.known;
  json j = json::object();
  j["p"] = k.p_known;
  j["threshold"] = a.known_threshold;
  j["continue_threshold"] = a.continue_threshold;
  j["hold"] = a.stop_hold;
  j["source"] = k.source;
  j["label"] = k.label;
  j["nearest"] = NearestJson(k);
  j["verdict"] = VerdictName(k.verdict);
  return j;
}

json ExpertPart(const Assessment& a) {
  const ExpertResult& x = a.expert;
  json j = json::object();
  j["threshold"] = a.expert_threshold;
  j["p_incompetent"] = x.p_incompetent;
  j["p_competent"] = x.p_competent;
  j["applies"] = x.applies;
  j["competent"] = x.competent;
  j["explanation"] = x.has_statements ? EvidenceJson(x.explanation, false) : json(nullptr);
  return j;
}

}  // namespace

json NearestJson(const CaZeroResult& k) {
  if (!k.has_nearest) return nullptr;
  json j = json::object();
  j["id"] = k.nearest_id;
  j["distance"] = k.distance;
  j["label"] = k.nearest_competent ? "competent" : "incompetent";
  return j;
}

json EvidenceJson(const ExpertEvidence& e, bool with_terms) {
  json j = json::object();
  j["statement_id"] = e.statement_id;
  j["statement"] = e.statement;
  j["competent"] = e.competent;
  j["environment"] = e.environment;
  j["visual"] = e.visual;
  j["semantic"] = e.semantic;
  j["p"] = e.p;
  j["path"] = e.path;
  j["rule"] = e.rule;
  if (with_terms) {
    json terms = json::array();
    for (const ExpertTerm& t : e.terms) {
      json term = json::object();
      term["environment"] = t.environment;
      term["visual"] = t.visual;
      term["semantic"] = t.semantic;
      terms.push_back(std::move(term));
    }
    j["terms"] = std::move(terms);
  }
  return j;
}

json AssessmentRecord(const Frame& frame, const Assessment& a) {
  json embedding = json::object();
  embedding["dims"] = frame.embedding.size();
  embedding["sha256"] = EmbeddingDigest(frame.embedding);
  json inputs = json::object();
  inputs["robot"] = a.robot;
  inputs["skill"] = a.skill;
  inputs["session"] = a.session;
  inputs["embedding"] = std::move(embedding);

  json outputs = json::object();
  outputs["assessment"] = a.id;
  outputs["known"] = KnownPart(a);
  outputs["expert"] = ExpertPart(a);
  outputs["verdict"] = VerdictName(a.decision.verdict);
  outputs["competence"] = a.decision.competence;
  outputs["source"] = a.decision.source;
  outputs["held"] = a.decision.held;
  outputs["action"] = ActionName(a.decision.action);
  json prompt = nullptr;
  if (a.prompt) {
    prompt = json::object();
    prompt["id"] = a.prompt->id;
    prompt["created"] = a.prompt->created;
    prompt["timed_out"] = a.prompt->timed_out;
  }
  outputs["prompt"] = std::move(prompt);

  json record = json::object();
  record["inputs"] = std::move(inputs);
  record["outputs"] = std::move(outputs);
  record["method"] = a.versions.method;
  record["versions"] = VersionsJson(a.versions);
  return record;
}

json VersionsJson(const Versions& v) {
  json j = json::object();
  j["method"] = v.method;
  j["vectors"] = v.vectors;
  j["embedder"] = v.embedder;
  j["references"] = v.references;
  j["calibration"] = v.calibration;
  j["knowledge"] = v.knowledge;
  j["settings"] = v.settings;
  return j;
}

ontology::AuditEntry AssessmentAuditEntry(const Frame& frame, const Assessment& a,
                                          const ontology::Actor& actor, const std::string& time) {
  ontology::AuditEntry entry;
  entry.actor = actor.name;
  entry.role = actor.role;
  entry.action = std::string(ontology::kAssessAction);
  entry.entity = "robot";
  entry.entity_id = a.robot;
  entry.time = time;
  entry.details_json = ontology::DumpJson(AssessmentRecord(frame, a));
  return entry;
}

}  // namespace kenning::reasoning
