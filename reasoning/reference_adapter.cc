#include "reasoning/reference_adapter.h"

namespace kenning::reasoning {

std::vector<EnvironmentImages> ToEnvironments(const references::ReferenceSet& set) {
  std::vector<EnvironmentImages> out;
  out.reserve(set.environments.size());
  for (const auto& env : set.environments) out.push_back({env.name, env.embeddings, env.phrase});
  return out;
}

LabelledSet ToLabelled(const references::ReferenceSet& set) {
  LabelledSet out;
  out.x = set.Stacked();
  out.label = set.RowEnvironments();
  for (const auto& env : set.environments) out.classes.push_back(env.name);
  return out;
}

}  // namespace kenning::reasoning
