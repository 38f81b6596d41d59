#include "reasoning/statement_preview.h"

#include <unordered_map>

namespace kenning::reasoning {

StatementPreview PreviewStatement(const ExpertModel& model, const ExpertStatement& statement,
                                  const ReferenceFrames& frames) {
  StatementPreview out;
  out.threshold = model.method().expert_threshold;
  out.action = statement.competent ? "continue" : "request_assistance";
  std::vector<int64_t> acted(frames.images_per_environment.size(), 0);
  static const std::vector<double> kNone;
  for (size_t i = 0; i < frames.environment.size(); ++i) {
    const ExpertResult r = model.Assess(frames.relatedness[i], 0,
                                        frames.membership.empty() ? kNone : frames.membership[i]);
    if (r.applies) ++acted[static_cast<size_t>(frames.environment[i])];
  }
  std::unordered_map<std::string, size_t> index;
  for (size_t e = 0; e < model.environment_names().size(); ++e) {
    index[model.environment_names()[e]] = e;
  }
  for (ExpertEvidence& evidence : model.Preview(statement)) {
    EnvironmentPreview p;
    const size_t e = index.at(evidence.environment);
    p.images = frames.images_per_environment[e];
    p.acted_on = acted[e];
    p.evidence = std::move(evidence);
    out.acted_on += p.acted_on;
    out.images += p.images;
    out.environments.push_back(std::move(p));
  }
  return out;
}

}  // namespace kenning::reasoning
