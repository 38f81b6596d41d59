#ifndef KENNING_REASONING_REFERENCE_ADAPTER_H_
#define KENNING_REASONING_REFERENCE_ADAPTER_H_

#include <vector>

#include "reasoning/evaluation.h"
#include "reasoning/visual_space.h"
#include "references/reference_set.h"

namespace kenning::reasoning {

//! The reference environments of a set, for VisualSpace and the service.
std::vector<EnvironmentImages> ToEnvironments(const references::ReferenceSet& set);

//! The same images as one labelled matrix (for `kenning eval`).
LabelledSet ToLabelled(const references::ReferenceSet& set);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_REFERENCE_ADAPTER_H_
