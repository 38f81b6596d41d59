#include "reasoning/expert_builder.h"

#include <utility>

#include "base/sha256.h"
#include "ontology/skill.h"
#include "reasoning/reference_frames.h"
#include "reasoning/statement_compiler.h"

namespace kenning::reasoning {

StatusOr<ExpertBuilder> ExpertBuilder::Create(const std::vector<EnvironmentImages>& references,
                                              const VisualSpace& visual,
                                              const SemanticSpace& semantic,
                                              const MethodConfig& method) {
  ExpertBuilder builder(semantic, method);
  const Eigen::Index envs = static_cast<Eigen::Index>(visual.environment_count());
  const Eigen::Index dim = static_cast<Eigen::Index>(semantic.dim());
  builder.env_words_raw_.resize(envs, dim);
  builder.env_words_unit_.resize(envs, dim);
  for (Eigen::Index e = 0; e < envs; ++e) {
    const EnvironmentImages& env = references[static_cast<size_t>(e)];
    auto p = semantic.Embed(env.phrase.empty() ? env.name : env.phrase);
    if (!p.ok()) {
      return p.status().WithContext("reference environment '" +
                                    visual.name(static_cast<size_t>(e)) +
                                    "' has no word vector; rename it or add an alias");
    }
    builder.env_words_raw_.row(e) = p->raw.transpose();
    builder.env_words_unit_.row(e) = p->unit.transpose();
  }
  return builder;
}

const search::Matrix& ExpertBuilder::EnvironmentWords() const {
  return method_.semantic == SemanticRelatedness::kCosine ? env_words_unit_ : env_words_raw_;
}

StatusOr<ExpertStatement> ExpertBuilder::Compile(const ontology::KnowledgeGraph& graph,
                                                 const ontology::CompetenceStatement& s,
                                                 const VisualSpace& visual) const {
  return CompileStatement(graph, s, visual.names(), *semantic_, method_);
}

StatusOr<std::map<std::string, SkillModel>> ExpertBuilder::Build(
    const ontology::KnowledgeGraph& graph,
    const std::vector<ontology::CompetenceStatement>& statements, const ModelSnapshot& snap,
    std::map<std::string, SkillModel> skills, std::string* digest,
    std::vector<std::string>* skipped) const {
  const VisualSpace& visual = *snap.visual;
  std::map<std::string, std::vector<ExpertStatement>> by_skill;
  std::string fingerprint;
  skipped->clear();
  for (const auto& s : statements) {
    if (s.deleted) continue;
    fingerprint += std::to_string(s.id) + ":" + std::to_string(s.version) + ";";
    auto compiled = Compile(graph, s, visual);
    if (!compiled.ok()) {
      skipped->push_back(compiled.status().message());
      continue;
    }
    by_skill[s.skill.empty() ? ontology::kDefaultSkill : s.skill].push_back(*std::move(compiled));
  }
  for (const auto& r : graph.relations()) fingerprint += "r" + std::to_string(r.id) + ";";
  for (auto& [name, model] : skills) model.expert = std::make_shared<const ExpertModel>();
  for (auto& [name, list] : by_skill) {
    // The skill's expert threshold decides when its statements apply.
    KENNING_ASSIGN_OR_RETURN(ExpertModel m,
                             ExpertModel::Build(EnvironmentWords(), visual.names(), std::move(list),
                                                snap.Policy(name).method));
    skills[name].expert = std::make_shared<const ExpertModel>(std::move(m));
  }
  *digest = std::to_string(statements.size()) + " statements, " +
            std::to_string(graph.relations().size()) + " relations @" +
            Sha256Hex(fingerprint).substr(0, 12);
  return skills;
}

StatusOr<StatementPreview> ExpertBuilder::Preview(const ontology::KnowledgeGraph& graph,
                                                  const ontology::CompetenceStatement& draft,
                                                  const ModelSnapshot& snap) const {
  KENNING_ASSIGN_OR_RETURN(ExpertStatement st, Compile(graph, draft, *snap.visual));
  // At the skill's expert threshold, as the statement would act once saved.
  const std::string skill = draft.skill.empty() ? ontology::kDefaultSkill : draft.skill;
  KENNING_ASSIGN_OR_RETURN(ExpertModel alone,
                           ExpertModel::Build(EnvironmentWords(), snap.visual->names(), {st},
                                              snap.Policy(skill).method));
  return PreviewStatement(alone, st, *ReferenceFrames::For(snap.visual));
}

}  // namespace kenning::reasoning
