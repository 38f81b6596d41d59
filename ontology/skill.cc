#include "ontology/skill.h"

#include <cmath>

#include "ontology/concept.h"

namespace kenning::ontology {

const char* FallbackActionName(FallbackAction a) {
  return a == FallbackAction::kContinue ? "continue" : "request_assistance";
}

StatusOr<FallbackAction> ParseFallbackAction(std::string_view name) {
  if (name == "request_assistance") return FallbackAction::kRequestAssistance;
  if (name == "continue") return FallbackAction::kContinue;
  return InvalidArgumentError("fallback '" + std::string(name) +
                              "' is not one of request_assistance, continue");
}

namespace {

// The open interval (0, 1) of a probability threshold.
Status CheckProbability(const std::optional<double>& v, const char* field) {
  if (!v || (std::isfinite(*v) && *v > 0 && *v < 1)) return Status::Ok();
  return InvalidArgumentError(std::string("setting '") + field +
                              "' must lie strictly between 0 and 1, or be null for the method's");
}

}  // namespace

Status ValidateSkillSettings(const SkillSettings& s) {
  KENNING_RETURN_IF_ERROR(CheckProbability(s.known_threshold, "known_threshold"));
  KENNING_RETURN_IF_ERROR(CheckProbability(s.expert_threshold, "expert_threshold"));
  if (s.continue_weight && !(std::isfinite(*s.continue_weight) && *s.continue_weight >= 1 &&
                             *s.continue_weight <= 1000)) {
    return InvalidArgumentError(
        "setting 'continue_weight' must be from 1 (a fault costs one question) to 1000, or null "
        "for the method's");
  }
  constexpr int64_t kWeek = 7 * 24 * 3600;
  if (s.prompt_timeout_s && (*s.prompt_timeout_s < 0 || *s.prompt_timeout_s > kWeek)) {
    return InvalidArgumentError("setting 'prompt_timeout_s' must be from 0 (never) to " +
                                std::to_string(kWeek) + " seconds, or null for the default " +
                                std::to_string(kDefaultPromptTimeoutS));
  }
  return Status::Ok();
}

StatusOr<std::string> SkillName(std::string_view text) {
  std::string name = NormalizeName(text);
  if (name.empty()) return InvalidArgumentError("a skill needs a name, e.g. 'person detection'");
  if (name.size() > kMaxSkillNameBytes) {
    return InvalidArgumentError("a skill name has at most " + std::to_string(kMaxSkillNameBytes) +
                                " bytes; this one has " + std::to_string(name.size()));
  }
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) {
      return InvalidArgumentError("a skill name must not contain control characters");
    }
  }
  return name;
}

}  // namespace kenning::ontology
