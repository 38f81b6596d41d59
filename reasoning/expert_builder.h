#ifndef KENNING_REASONING_EXPERT_BUILDER_H_
#define KENNING_REASONING_EXPERT_BUILDER_H_

#include <map>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "ontology/competence_statement.h"
#include "ontology/knowledge_graph.h"
#include "reasoning/method.h"
#include "reasoning/model_snapshot.h"
#include "reasoning/semantic_space.h"
#include "reasoning/statement_preview.h"
#include "reasoning/visual_space.h"
#include "search/types.h"

namespace kenning::reasoning {

//! Statement compilation: the stored statements of every skill as the
//! CA-expert models a snapshot carries, and the preview of a statement not
//! yet saved. Holds the reference environments' word vectors, embedded once.
//!
//! Thread-safety: immutable after Create; any number of threads may call it.
class ExpertBuilder {
 public:
  //! Embeds the name (or phrase) of each reference environment, in `visual`'s
  //! order (`references[e]` is environment e). NotFound names an environment
  //! without a word vector. `semantic` must outlive the builder.
  static StatusOr<ExpertBuilder> Create(const std::vector<EnvironmentImages>& references,
                                        const VisualSpace& visual, const SemanticSpace& semantic,
                                        const MethodConfig& method);

  //! `skills` with each one's expert model built from `statements` (deleted
  //! ones left out) at the skill's expert threshold; a statement that does
  //! not compile is left out and its reason added to `*skipped`. `*digest`
  //! names the statements and relations in force (Versions::knowledge).
  StatusOr<std::map<std::string, SkillModel>> Build(
      const ontology::KnowledgeGraph& graph,
      const std::vector<ontology::CompetenceStatement>& statements, const ModelSnapshot& snap,
      std::map<std::string, SkillModel> skills, std::string* digest,
      std::vector<std::string>* skipped) const;

  //! What `draft` would do once saved, at its skill's expert threshold.
  StatusOr<StatementPreview> Preview(const ontology::KnowledgeGraph& graph,
                                     const ontology::CompetenceStatement& draft,
                                     const ModelSnapshot& snap) const;

 private:
  ExpertBuilder(const SemanticSpace& semantic, const MethodConfig& method)
      : semantic_(&semantic), method_(method) {}
  StatusOr<ExpertStatement> Compile(const ontology::KnowledgeGraph& graph,
                                    const ontology::CompetenceStatement& s,
                                    const VisualSpace& visual) const;
  // The environments' word vectors as the method's relatedness reads them.
  const search::Matrix& EnvironmentWords() const;

  const SemanticSpace* semantic_;
  MethodConfig method_;
  search::Matrix env_words_raw_, env_words_unit_;
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_EXPERT_BUILDER_H_
