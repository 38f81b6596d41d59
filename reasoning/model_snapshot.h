#ifndef KENNING_REASONING_MODEL_SNAPSHOT_H_
#define KENNING_REASONING_MODEL_SNAPSHOT_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "reasoning/ca_expert.h"
#include "reasoning/memory.h"
#include "reasoning/method.h"
#include "reasoning/skill_policy.h"
#include "reasoning/visual_space.h"

namespace kenning::reasoning {

//! What produced an answer; every assessment carries it.
struct Versions {
  std::string method;
  std::string vectors;      //!< word-vector file and its source checksum
  std::string embedder;     //!< visual embedder name and version
  std::string references;   //!< reference set name and size
  std::string calibration;  //!< "S*=0.743 scale=0.933 n=2985"
  std::string knowledge;    //!< digest of the statements and relations in force
  std::string settings;     //!< the skill's settings in force (SkillPolicy::summary)
};

//! One skill's memory and statements.
struct SkillModel {
  std::shared_ptr<const Memory> memory = std::make_shared<Memory>();
  std::shared_ptr<const ExpertModel> expert = std::make_shared<ExpertModel>();
};

//! Everything an assessment reads, immutable once published. Writers build a
//! new snapshot (sharing unchanged parts) and swap it in atomically, so
//! readers never wait and never see a half-applied update.
struct ModelSnapshot {
  MethodConfig method;
  SpaceCalibration calibration;
  std::shared_ptr<const VisualSpace> visual;
  std::map<std::string, SkillModel> skills;  //!< by skill name
  //! Each stored skill's settings applied; a skill not stored yet has
  //! `default_policy` (the method as it is).
  std::map<std::string, SkillPolicy> policies;
  SkillPolicy default_policy;
  Versions versions;
  //! Statements CA-expert cannot use, each with the reason (e.g. no known
  //! word in its concept and no graph relation).
  std::vector<std::string> skipped_statements;

  //! The skill's model, or an empty one (no memory, no statements).
  const SkillModel& Skill(const std::string& name) const {
    static const SkillModel kEmpty;
    auto it = skills.find(name);
    return it == skills.end() ? kEmpty : it->second;
  }
  const SkillPolicy& Policy(const std::string& name) const {
    auto it = policies.find(name);
    return it == policies.end() ? default_policy : it->second;
  }
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_MODEL_SNAPSHOT_H_
