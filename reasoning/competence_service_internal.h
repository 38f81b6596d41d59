#ifndef KENNING_REASONING_COMPETENCE_SERVICE_INTERNAL_H_
#define KENNING_REASONING_COMPETENCE_SERVICE_INTERNAL_H_

// Helpers shared by the competence service's source files; not an API.

#include <string>
#include <vector>

#include "ontology/memory_records.h"
#include "ontology/skill.h"
#include "search/types.h"

namespace kenning::reasoning::service_internal {

//! Joins map key parts ("skill\x1frobot", "skill\x1frobot\x1fsession").
inline std::string Key(const std::string& a, const std::string& b) { return a + '\x1f' + b; }

//! The key of a robot's session in SessionStates.
inline std::string SessionKey(const std::string& skill, const std::string& robot,
                              const std::string& session) {
  return Key(skill, Key(robot, session));
}

//! The prompt's skill, the default one when it names none.
inline std::string SkillOf(const ontology::FeedbackPrompt& p) {
  return p.skill.empty() ? ontology::kDefaultSkill : p.skill;
}

inline search::Vector ToVector(const std::vector<float>& v) {
  return Eigen::Map<const search::Vector>(v.data(), static_cast<Eigen::Index>(v.size()));
}

inline std::vector<float> ToFloats(const search::Vector& v) {
  return {v.data(), v.data() + v.size()};
}

}  // namespace kenning::reasoning::service_internal

#endif  // KENNING_REASONING_COMPETENCE_SERVICE_INTERNAL_H_
