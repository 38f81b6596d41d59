#ifndef KENNING_SERVER_ASSESSMENT_JSON_H_
#define KENNING_SERVER_ASSESSMENT_JSON_H_

#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "ontology/memory_records.h"
#include "reasoning/competence_service.h"
#include "server/robot_log.h"

namespace kenning::server {

//! The wire form of kenning's answers (docs/api.md); domain types stay
//! free of JSON.
nlohmann::json ToJson(const reasoning::Assessment& a, const std::string& time);
nlohmann::json ToJson(const TimelinePoint& p);
//! `assessment`: the JSON of the assessment that raised it, or null;
//! `deadline`: when a pending prompt stops waiting (CompetenceService::
//! Deadline), shown with whether `now_ms` is past it and the fallback.
nlohmann::json PromptJson(const ontology::FeedbackPrompt& p, const nlohmann::json& assessment,
                          const std::optional<reasoning::PromptDeadline>& deadline, int64_t now_ms);

//! The timeline point an assessment adds.
TimelinePoint ToPoint(const reasoning::Assessment& a, const std::string& time);

}  // namespace kenning::server

#endif  // KENNING_SERVER_ASSESSMENT_JSON_H_
