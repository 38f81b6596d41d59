#ifndef KENNING_ONTOLOGY_SKILL_H_
#define KENNING_ONTOLOGY_SKILL_H_

#include <cstddef>
#include <cstdint>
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

//! A task the robot's AI performs ("person detection"). Competence is always
//! about a skill; the name is unique (case-insensitive) and is the key other
//! records use to refer to the skill, always folded (SkillName).
struct Skill {
  int64_t id = 0;
  std::string name;
  std::string description;
  std::string created_by;
  std::string created_at;  //!< UTC ISO-8601 with ms

  friend bool operator==(const Skill&, const Skill&) = default;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SKILL_H_
