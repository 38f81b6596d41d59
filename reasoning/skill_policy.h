#ifndef KENNING_REASONING_SKILL_POLICY_H_
#define KENNING_REASONING_SKILL_POLICY_H_

#include <cstdint>
#include <string>

#include "ontology/skill.h"
#include "reasoning/method.h"

namespace kenning::reasoning {

//! A skill's settings (ontology::SkillSettings) applied to the service's
//! method: what its frames are assessed with and what its robots are told
//! when nobody answers a prompt in time.
struct SkillPolicy {
  //! The service's method with the skill's known threshold, expert threshold
  //! and continue weight where it sets them.
  MethodConfig method;
  int64_t prompt_timeout_ms = ontology::kDefaultPromptTimeoutS * 1000;  //!< 0: never
  ontology::FallbackAction fallback = ontology::FallbackAction::kRequestAssistance;
  int64_t version = 0;  //!< the skill's settings version; 0: the skill is not stored yet
  //! Every value in force, as answers name it in versions.settings:
  //! "v2 known_threshold=0.6 expert_threshold=0.5 continue_weight=1
  //! prompt_timeout_s=300 fallback=request_assistance".
  std::string summary;
};

//! The policy of a skill with `settings` at `version` under `method`.
SkillPolicy MakeSkillPolicy(const MethodConfig& method, const ontology::SkillSettings& settings,
                            int64_t version);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_SKILL_POLICY_H_
