#ifndef KENNING_REASONING_ASSESSMENT_RECORD_H_
#define KENNING_REASONING_ASSESSMENT_RECORD_H_

#include <string>

#include <nlohmann/json.hpp>

#include "ontology/audit_record.h"
#include "reasoning/competence_service.h"

namespace kenning::reasoning {

//! The details of an assessment's audit row, the one definition every writer
//! uses (the API's batcher, `kenning assess --record`):
//!   {"inputs":   {robot, skill, session, embedding: {dims, sha256}},
//!    "outputs":  {assessment, known: {p, threshold, continue_threshold, hold,
//!                 source, label, nearest, verdict}, expert: {threshold,
//!                 p_incompetent, p_competent, applies, competent,
//!                 explanation}, verdict, competence, source, held, action,
//!                 prompt},
//!    "method":   the method's name,
//!    "versions": {method, vectors, embedder, references, calibration, knowledge,
//!                 settings}}.
//! Enough to rebuild the verdict and action by the rule of reasoning/decision.h
//! without the service (docs/api.md, "An assessment's audit row"); no raw
//! embedding, only its digest (SHA-256 of the floats as sent, little-endian).
nlohmann::json AssessmentRecord(const Frame& frame, const Assessment& a);

//! {id, distance, label} of the memory that decided, null with an empty
//! memory: as the answer's known.nearest and the row's outputs.known.nearest.
nlohmann::json NearestJson(const CaZeroResult& k);

//! A statement's explanation {statement_id, statement, competent,
//! environment, visual, semantic, p, path, rule}, and with `with_terms` the
//! sum rule's terms (the answer has them, the audit row does not).
nlohmann::json EvidenceJson(const ExpertEvidence& e, bool with_terms);

//! {method, vectors, embedder, references, calibration, knowledge, settings}: the
//! versions as every answer and audit row names them.
nlohmann::json VersionsJson(const Versions& v);

//! The whole audit entry: action "assess", entity "robot", the robot's id,
//! `time` (empty: when the row is written) and AssessmentRecord as details.
ontology::AuditEntry AssessmentAuditEntry(const Frame& frame, const Assessment& a,
                                          const ontology::Actor& actor,
                                          const std::string& time = "");

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_ASSESSMENT_RECORD_H_
