#include "reasoning/statement_compiler.h"

namespace kenning::reasoning {

std::string StatementText(const ontology::CompetenceStatement& s) {
  if (!s.source_text.empty()) return s.source_text;
  return std::string(s.polarity == ontology::Polarity::kCompetent ? "competent in "
                                                                  : "not competent in ") +
         s.concept_text;
}

StatusOr<ExpertStatement> CompileStatement(const ontology::KnowledgeGraph& graph,
                                           const ontology::CompetenceStatement& s,
                                           const std::vector<std::string>& environments,
                                           const SemanticSpace& semantic,
                                           const MethodConfig& method) {
  const ontology::Concept* concept_node = graph.Resolve(s.concept_text);
  std::string phrase = s.concept_text;
  if (concept_node != nullptr) {
    phrase = concept_node->phrase.empty() ? concept_node->name : concept_node->phrase;
  }
  ExpertStatement out;
  out.id = s.id;
  out.competent = s.polarity == ontology::Polarity::kCompetent;
  out.text = StatementText(s);
  out.concept_name = s.concept_text;
  auto p = semantic.Embed(phrase);
  if (p.ok()) {
    out.concept_vector = SemanticSpace::For(*p, method);
  } else if (concept_node == nullptr) {
    return p.status().WithContext("statement " + std::to_string(s.id) + " '" + out.text + "'");
  } else {
    out.concept_vector = search::Vector::Zero(static_cast<Eigen::Index>(semantic.dim()));
  }
  if (concept_node == nullptr) return out;
  for (size_t e = 0; e < environments.size(); ++e) {
    const ontology::Concept* env = graph.Resolve(environments[e]);
    if (env == nullptr) continue;
    auto best = graph.BestPath(env->id, concept_node->id);
    if (!best.has_value()) continue;
    std::string described = best->path.empty() ? env->name + " is " + concept_node->name
                                               : graph.DescribePath(best->path);
    out.graph[e] = {best->weight, described};
  }
  // Once the graph places some reference environments under the concept, it
  // is the expert's definition of it: the others are not under it, whatever
  // the word vectors say (wink puts "living room" nearer "nature" than
  // "mountain"). A concept the graph places nothing under keeps the words.
  if (!out.graph.empty()) {
    for (size_t e = 0; e < environments.size(); ++e) {
      if (!out.graph.count(e)) {
        out.graph[e] = {0.0, environments[e] + " is not under " + concept_node->name +
                                 " in the knowledge graph"};
      }
    }
  }
  return out;
}

}  // namespace kenning::reasoning
