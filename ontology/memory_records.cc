#include "ontology/memory_records.h"

namespace kenning::ontology {

std::string_view ExperienceSourceName(ExperienceSource source) {
  switch (source) {
    case ExperienceSource::kHuman: return "human";
    case ExperienceSource::kPropagated: return "propagated";
    case ExperienceSource::kImported: return "imported";
  }
  return "human";
}

StatusOr<ExperienceSource> ParseExperienceSource(std::string_view name) {
  if (name == "human") return ExperienceSource::kHuman;
  if (name == "propagated") return ExperienceSource::kPropagated;
  if (name == "imported") return ExperienceSource::kImported;
  return InvalidArgumentError("unknown experience source '" + std::string(name) +
                              "'; use human, propagated or imported");
}

std::string_view PromptStatusName(PromptStatus status) {
  return status == PromptStatus::kAnswered ? "answered" : "pending";
}

StatusOr<PromptStatus> ParsePromptStatus(std::string_view name) {
  if (name == "pending") return PromptStatus::kPending;
  if (name == "answered") return PromptStatus::kAnswered;
  return InvalidArgumentError("unknown prompt status '" + std::string(name) +
                              "'; use pending or answered");
}

}  // namespace kenning::ontology
