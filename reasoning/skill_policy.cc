#include "reasoning/skill_policy.h"

#include <cstdio>

namespace kenning::reasoning {

SkillPolicy MakeSkillPolicy(const MethodConfig& method, const ontology::SkillSettings& settings,
                            int64_t version) {
  SkillPolicy p;
  p.method = method;
  if (settings.known_threshold) {
    // The threshold of an incompetent verdict: the calibrated one's when the
    // method is calibrated (the kernel's then only gathers prompts' frames).
    if (p.method.known_calibration.enabled) {
      p.method.known_calibration.stop_probability = *settings.known_threshold;
    } else {
      p.method.known_threshold = *settings.known_threshold;
    }
  }
  if (settings.expert_threshold) p.method.expert_threshold = *settings.expert_threshold;
  if (settings.continue_weight) p.method.continue_weight = *settings.continue_weight;
  const int64_t timeout_s = settings.prompt_timeout_s.value_or(ontology::kDefaultPromptTimeoutS);
  p.prompt_timeout_ms = timeout_s * 1000;
  p.fallback = settings.fallback.value_or(ontology::FallbackAction::kRequestAssistance);
  p.version = version;
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "v%lld known_threshold=%g expert_threshold=%g continue_weight=%g "
                "prompt_timeout_s=%lld fallback=%s",
                static_cast<long long>(version), StopThreshold(p.method), p.method.expert_threshold,
                p.method.continue_weight, static_cast<long long>(timeout_s),
                ontology::FallbackActionName(p.fallback));
  p.summary = buf;
  return p;
}

}  // namespace kenning::reasoning
