#ifndef KENNING_ONTOLOGY_SKILL_H_
#define KENNING_ONTOLOGY_SKILL_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "base/status_or.h"

namespace kenning::ontology {

//! The skill every store has from its first schema version; statements,
//! memory and prompts that name no skill belong to it.
inline constexpr char kDefaultSkill[] = "default";

//! The longest skill name, in bytes (folded).
inline constexpr size_t kMaxSkillNameBytes = 128;

//! The one rule for skill names, applied wherever a name comes in (the API's
//! skills, frames, statements and filters, knowledge import, the command
//! line): names are case-insensitive and are stored and compared folded, as
//! NormalizeName folds them (lower case, trimmed, inner white space one
//! space), so "Person  Detection" and "person detection" are one skill.
//! Returns `text` folded; InvalidArgument, naming what is wrong, when the
//! folded name is empty, longer than kMaxSkillNameBytes or holds a control
//! character.
StatusOr<std::string> SkillName(std::string_view text);

//! What a robot is told when nobody answers its prompt in time.
enum class FallbackAction {
  kRequestAssistance,  //!< stop and call for help (the default)
  kContinue,           //!< go on: only for skills where an unneeded stop costs more than a fault
};
const char* FallbackActionName(FallbackAction a);
StatusOr<FallbackAction> ParseFallbackAction(std::string_view name);

//! A prompt's time to answer when a skill does not set one.
inline constexpr int64_t kDefaultPromptTimeoutS = 300;

//! A skill's own settings. Each one that is unset keeps the method's value
//! (known and expert threshold, continue weight) or the default
//! (kDefaultPromptTimeoutS, FallbackAction::kRequestAssistance). An admin
//! changes them through the API; every answer names the values in force.
struct SkillSettings {
  std::optional<double> known_threshold;   //!< P(known) at which memory decides, in (0, 1)
  std::optional<double> expert_threshold;  //!< P(statement) at which it applies, in (0, 1)
  std::optional<double> continue_weight;   //!< cost of an unsafe continue in asks, ≥ 1
  //! Seconds a prompt waits for an answer before its robot is told the
  //! fallback; 0: prompts never time out. At most a week.
  std::optional<int64_t> prompt_timeout_s;
  std::optional<FallbackAction> fallback;

  friend bool operator==(const SkillSettings&, const SkillSettings&) = default;
};

//! Ok, or InvalidArgument naming the first field out of range and its range.
Status ValidateSkillSettings(const SkillSettings& settings);

//! A task the robot's AI performs ("person detection"). Competence is always
//! about a skill; the name is unique (case-insensitive) and is the key other
//! records use to refer to the skill, always folded (SkillName).
struct Skill {
  int64_t id = 0;
  std::string name;
  std::string description;
  std::string created_by;
  std::string created_at;  //!< UTC ISO-8601 with ms
  SkillSettings settings;
  int64_t version = 1;  //!< +1 on every settings change (optimistic edits)

  friend bool operator==(const Skill&, const Skill&) = default;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SKILL_H_
