// CompetenceService: compiling statements and previewing one not yet saved.

#include "reasoning/competence_service.h"
#include "reasoning/statement_compiler.h"

namespace kenning {

StatusOr<ExpertStatement> CompetenceService::Compile(const ontology::KnowledgeGraph& graph,
                                                     const ontology::CompetenceStatement& s,
                                                     const VisualSpace& visual) const {
  return CompileStatement(graph, s, visual.names(), *options_.semantic, options_.method);
}

StatusOr<StatementPreview> CompetenceService::Preview(const std::string& concept_text,
                                                      bool competent, const std::string& text,
                                                      const std::string& skill) const {
  std::shared_ptr<const ModelSnapshot> snap = snapshot();
  KENNING_ASSIGN_OR_RETURN(ontology::KnowledgeGraph graph, store_.LoadGraph());
  ontology::CompetenceStatement draft;
  draft.polarity = competent ? ontology::Polarity::kCompetent : ontology::Polarity::kNotCompetent;
  draft.concept_text = concept_text;
  draft.source_text = text;
  draft.skill = skill;
  KENNING_ASSIGN_OR_RETURN(ExpertStatement st, Compile(graph, draft, *snap->visual));
  const bool cosine = options_.method.semantic == SemanticRelatedness::kCosine;
  // At the skill's expert threshold, as the statement would act once saved.
  const std::string folded = skill.empty() ? ontology::kDefaultSkill : skill;
  KENNING_ASSIGN_OR_RETURN(
      ExpertModel alone,
      ExpertModel::Build(cosine ? env_words_unit_ : env_words_raw_, snap->visual->names(), {st},
                         snap->Policy(folded).method));
  return PreviewStatement(alone, st, *ReferenceFrames::For(snap->visual));
}

}  // namespace kenning
