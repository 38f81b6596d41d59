#ifndef KENNING_REASONING_STATEMENT_COMPILER_H_
#define KENNING_REASONING_STATEMENT_COMPILER_H_

#include <string>
#include <vector>

#include "base/status_or.h"
#include "ontology/competence_statement.h"
#include "ontology/knowledge_graph.h"
#include "reasoning/ca_expert.h"
#include "reasoning/method.h"
#include "reasoning/semantic_space.h"

namespace kenning::reasoning {

//! "not competent in nature" when the statement has no source text.
std::string StatementText(const ontology::CompetenceStatement& s);

//! Turns a stored statement into what CA-expert scores, for the reference
//! environments `environments` (VisualSpace order):
//! - the concept is the graph concept the statement's text resolves to
//!   (KnowledgeGraph::Resolve), embedded by its phrase, else the text itself;
//! - each environment with a path to that concept (KnowledgeGraph::BestPath:
//!   is_a upwards, related_to either way, weights multiplied) gets the best
//!   path's weight and description in ExpertStatement::graph; once any does,
//!   the graph defines the concept and every other environment gets 0.
//! NotFound (with the statement named) when neither a word vector nor the
//! graph knows the concept.
StatusOr<ExpertStatement> CompileStatement(const ontology::KnowledgeGraph& graph,
                                           const ontology::CompetenceStatement& s,
                                           const std::vector<std::string>& environments,
                                           const SemanticSpace& semantic,
                                           const MethodConfig& method);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_STATEMENT_COMPILER_H_
