#ifndef KENNING_REASONING_STATEMENT_EVALUATION_H_
#define KENNING_REASONING_STATEMENT_EVALUATION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "ontology/knowledge_graph.h"
#include "reasoning/evaluation.h"
#include "reasoning/method.h"
#include "reasoning/reference_frames.h"
#include "reasoning/semantic_space.h"
#include "reasoning/visual_space.h"

namespace kenning::reasoning {

//! What a statement needs besides the graph: the reference environments'
//! names and their phrases in the word space (E × D, the method's form).
struct StatementWorld {
  std::vector<std::string> environments;
  search::Matrix environment_words;
  const SemanticSpace* semantic = nullptr;
  MethodConfig method;
};

//! Held-out frames (classes named as the references' environments) as
//! CA-expert reads them, in the layout of ReferenceFrames. InvalidArgument
//! for a class that is no reference environment.
StatusOr<ReferenceFrames> QueryFrames(const VisualSpace& visual, const LabelledSet& queries);

//! The reference environments `truth` places under the concept (a path of
//! positive weight; KnowledgeGraph::BestPath), by index. InvalidArgument when
//! it places none.
StatusOr<std::vector<bool>> EnvironmentsUnder(const std::string& concept_text,
                                              const ontology::KnowledgeGraph& truth,
                                              const StatementWorld& world);

//! "not competent in <concept>" alone (no memory, as on a fresh store):
//! how many frames of the environments under it, and of the others, it
//! sends to request_assistance (P(incompetent) ≥ the method's threshold).
struct StatementRates {
  std::string concept_text;
  std::vector<std::string> under;  //!< environments the truth graph puts under it
  int64_t under_frames = 0, under_acted = 0;
  int64_t other_frames = 0, other_acted = 0;
  double under_share() const { return under_frames ? double(under_acted) / under_frames : 0; }
  double other_share() const { return other_frames ? double(other_acted) / other_frames : 0; }
};
StatusOr<StatementRates> RateStatement(const std::string& concept_text,
                                       const ontology::KnowledgeGraph& graph,
                                       const ontology::KnowledgeGraph& truth,
                                       const StatementWorld& world, const ReferenceFrames& frames);

//! Fits MethodConfig::word_calibration by logistic regression (Newton's
//! method, a small ridge) of "environment e is under concept c" in `truth`
//! on (z_e, s_e) over every pair of a concept in `concepts` and a reference
//! environment. `concepts` must not resolve to a graph concept in the graph
//! statements are scored with, or their word similarity is never used.
StatusOr<WordCalibration> FitWordCalibration(const std::vector<std::string>& concepts,
                                             const ontology::KnowledgeGraph& truth,
                                             const StatementWorld& world);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_STATEMENT_EVALUATION_H_
