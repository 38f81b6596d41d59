#include "reasoning/method.h"

namespace kenning {

MethodConfig PaperMethod() {
  MethodConfig m;
  m.name = "paper";
  m.features = VisualFeatures::kRaw;
  m.known = KnownMeasure::kNearestKernel;
  m.visual = VisualRelatedness::kPrototypeKernel;
  m.semantic = SemanticRelatedness::kEuclideanKernel;
  m.known_threshold = 0.5;
  m.competence_k = 1;
  m.expert_threshold = 0.5;
  return m;
}

MethodConfig DefaultMethod() {
  MethodConfig m;
  m.name = "default";
  m.features = VisualFeatures::kL2Normalised;
  m.known = KnownMeasure::kEnvironmentOverlap;
  m.overlap_k = 20;
  m.fit_share_width = true;
  m.sharp_overlap = true;
  m.visual = VisualRelatedness::kKernelMassShare;
  m.semantic = SemanticRelatedness::kCosine;
  m.known_threshold = 0.5;
  m.competence_k = 1;
  m.expert_threshold = 0.3;
  // Fitted by `kenning eval-statements --dataset scene15` on its 14
  // validation concepts × the 15 scene15 environments (wink 100-d); see
  // docs/evaluation-expert.md.
  m.word_calibration = {true, 0.928, -0.064, -1.768};
  return m;
}

std::vector<std::string> MethodNames() { return {"default", "paper"}; }

StatusOr<MethodConfig> MethodByName(const std::string& name) {
  if (name == "paper") return PaperMethod();
  if (name == "default") return DefaultMethod();
  return NotFoundError("unknown method '" + name + "'; the methods are: default, paper");
}

}  // namespace kenning
