#include "reasoning/method.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace kenning::reasoning {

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
  m.merge_fraction = 0.1;
  m.overlap_k = 20;
  m.fit_share_width = true;
  m.sharp_overlap = true;
  // Chosen on the validation half of scene15 test (docs/evaluation.md): with
  // the overlap deciding `continue`, 23% of the frames of routes through
  // environments the references do not show were unsafe; without, 0.05%.
  m.overlap_continues = false;
  // Chosen on the validation camera sweeps (docs/evaluation.md, "Flapping"):
  // flaps per visit 0.154 -> 0.050 outside the references, 0.054 -> 0.013
  // inside, unsafe 0 either way (hold 0.8: 0.125 and 0.029).
  m.stop_hold = 0.5;
  m.visual = VisualRelatedness::kKernelMassShare;
  m.semantic = SemanticRelatedness::kCosine;
  m.known_threshold = 0.5;
  m.competence_k = 1;
  m.expert_threshold = 0.3;
  // Fitted by `kenning eval-statements --dataset scene15` on its 14
  // validation concepts × the 15 scene15 environments (wink 100-d); see
  // docs/evaluation-expert.md.
  m.word_calibration = {true, 0.928, -0.064, -1.768};
  // CA-zero calibrated on routes and on the known/novel setting: fitted by
  // `kenning eval --fit-known --fit-known-novel 1 --methods
  // default/calibrated=0/weight=20` on the validation half of scene15 test
  // (split seed 101; the fit asks as the given method does; XNNPACK's
  // MobileNetV2 embeddings). The known/novel examples (a memory of every
  // reference image of the known classes, as a long-running service holds)
  // weigh as much as the routes': ECE of P(known) there 0.060 against 0.127
  // fitted on routes alone, for 39.7% / 40.2% photo frames asked outside /
  // inside against 37.0% / 37.3% (the latter at weight 50). The continue
  // weight (continue at P ≥ 1 − 0.1 / 20 = 0.995) chosen there as the fewest
  // questions on photos with no unsafe verdict on the camera sweeps (weight
  // 10: 0.02% of the decided sweep frames outside the references unsafe).
  // The environment terms counting for going on too (`default/envs=1`) ask
  // fewer but calibrate P(known) worse and give more unsafe photo verdicts;
  // docs/evaluation.md, "Honest selection".
  m.known_calibration.enabled = true;
  m.known_calibration.weights = {-0.5386, 16.5810, -14.0377, -1.6729, -11.6438, 4.8654,
                                 -1.1706, 1.2404,  0.0607,   -2.7050, 15.4839,  -10.5266};
  m.known_calibration.stop_probability = 0.9;
  m.continue_weight = 20;
  return m;
}

double ContinueThreshold(const MethodConfig& method) {
  const double w = std::max(1.0, method.continue_weight);
  return 1.0 - (1.0 - StopThreshold(method)) / w;
}

double StopThreshold(const MethodConfig& method) {
  return method.known_calibration.enabled ? method.known_calibration.stop_probability
                                          : method.known_threshold;
}

std::vector<std::string> MethodNames() { return {"default", "paper"}; }

StatusOr<MethodConfig> MethodByName(const std::string& name) {
  if (name == "paper") return PaperMethod();
  if (name == "default") return DefaultMethod();
  return NotFoundError("unknown method '" + name + "'; the methods are: default, paper");
}

StatusOr<MethodConfig> MethodFromSpec(const std::string& spec) {
  std::stringstream parts(spec);
  std::string name, setting;
  std::getline(parts, name, '/');
  KENNING_ASSIGN_OR_RETURN(MethodConfig m, MethodByName(name));
  while (std::getline(parts, setting, '/')) {
    const size_t eq = setting.find('=');
    const std::string key = setting.substr(0, eq);
    const char* text = eq == std::string::npos ? "" : setting.c_str() + eq + 1;
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (*text == '\0' || *end != '\0') {
      return InvalidArgumentError("method '" + spec + "': '" + setting + "' is not key=number");
    }
    if (key == "threshold") {
      m.known_threshold = value;
    } else if (key == "weight") {
      m.continue_weight = value;
    } else if (key == "coverage") {
      m.overlap_min_coverage = value;
    } else if (key == "peak") {
      m.overlap_min_peak = value;
    } else if (key == "overlap_continues") {
      m.overlap_continues = value != 0;
    } else if (key == "k") {
      m.overlap_k = static_cast<int>(value);
    } else if (key == "merge") {
      if (value < 0) {
        return InvalidArgumentError("method '" + spec + "': merge must be 0 or more");
      }
      m.merge_fraction = value;
    } else if (key == "hold") {
      if (value < 0 || value > 1) {
        return InvalidArgumentError("method '" + spec + "': hold must be from 0 to 1");
      }
      m.stop_hold = value;
    } else if (key == "calibrated") {
      m.known_calibration.enabled = value != 0;
    } else if (key == "envs") {
      m.known_calibration.competent_environments = value != 0;
    } else if (key == "stop") {
      if (value <= 0 || value >= 1) {
        return InvalidArgumentError("method '" + spec + "': stop must lie between 0 and 1");
      }
      m.known_calibration.stop_probability = value;
    } else {
      return InvalidArgumentError(
          "method '" + spec + "': unknown setting '" + key +
          "'; the settings are threshold, weight, coverage, peak, overlap_continues, k, merge, "
          "hold, calibrated, stop, envs");
    }
  }
  m.name = spec;
  return m;
}

}  // namespace kenning::reasoning
