#ifndef KENNING_ONTOLOGY_SKILL_H_
#define KENNING_ONTOLOGY_SKILL_H_

#include <cstdint>
#include <string>

namespace kenning::ontology {

//! The skill every store has from its first schema version; statements,
//! memory and prompts that name no skill belong to it.
inline constexpr char kDefaultSkill[] = "default";

//! A task the robot's AI performs ("person detection"). Competence is always
//! about a skill; the name is unique (case-insensitive) and is the key other
//! records use to refer to the skill.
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
