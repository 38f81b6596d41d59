#ifndef KENNING_ONTOLOGY_KNOWLEDGE_GRAPH_H_
#define KENNING_ONTOLOGY_KNOWLEDGE_GRAPH_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "base/status_or.h"
#include "ontology/concept.h"

namespace kenning::ontology {

//! An ancestor of a concept over is_a edges, with the edges that lead there
//! (path.front().from is the concept, path.back().to is the ancestor); every
//! edge carries the author who stated it.
struct Ancestor {
  int64_t concept_id = 0;
  std::vector<Relation> path;
};

//! The weight an edge carries along a path: its own weight when stated, else
//! 1 for is_a (a kind of) and kRelatedToWeight for related_to (associated
//! with, a weaker statement).
constexpr double kRelatedToWeight = 0.5;
double EdgeWeight(const Relation& r);

//! How strongly one concept falls under another: the best path and its
//! weight, the product of its edges' EdgeWeight. `path` is in the order it is
//! walked (path.front().from is the start, path.back().to the end); a
//! related_to edge walked backwards appears with from and to swapped (it is
//! symmetric; its id is the stored one).
struct WeightedPath {
  double weight = 0;
  std::vector<Relation> path;
};

//! The in-memory graph of concepts and relations, with the rules every change
//! must keep: unique names and aliases, relations between known concepts, no
//! duplicate edges, no self-loops, no is_a cycles. A value type: copy it to
//! snapshot. Thread-compatible (const methods may run concurrently).
class KnowledgeGraph {
 public:
  KnowledgeGraph() = default;

  //! Builds a graph from stored rows, checking every rule as if the rows were
  //! added in order; the first violation is returned.
  static StatusOr<KnowledgeGraph> Build(const std::vector<Concept>& concepts,
                                        const std::vector<Relation>& relations);

  //! Ok if a concept with this draft could be added (or, with `replacing_id`,
  //! could replace that concept): a non-empty name and no name or alias taken
  //! by another concept (Conflict naming the holder).
  Status CheckConcept(const ConceptDraft& draft, int64_t replacing_id = 0) const;
  //! Ok if the edge could be added: NotFound for an unknown concept id,
  //! InvalidArgument for a self-loop or an is_a cycle (the message names the
  //! cycle, "a is_a b is_a a"), Conflict for a duplicate edge.
  Status CheckRelation(const RelationDraft& draft) const;

  //! Checks, then adds. The id must be new.
  Status AddConcept(Concept concept_value);
  Status AddRelation(Relation relation);
  //! Removes a relation by id; NotFound when absent.
  Status RemoveRelation(int64_t id);

  const std::vector<Concept>& concepts() const { return concepts_; }
  const std::vector<Relation>& relations() const { return relations_; }

  //! The concept with this id, or nullptr.
  const Concept* Get(int64_t id) const;
  //! The concept whose name or alias equals `name` (NormalizeName), or nullptr.
  const Concept* Find(std::string_view name) const;
  //! Like Find, and then tolerant of how experts write: drops a trailing
  //! "environment(s)", "area(s)", "scene(s)", "place(s)" and tries the singular
  //! of the last word ("lab rooms" -> "lab room", "beaches" -> "beach").
  //! nullptr when nothing matches.
  const Concept* Resolve(std::string_view text) const;

  //! All is_a ancestors of `id`, nearest first (breadth-first; each with one
  //! shortest path). Empty for an unknown id.
  std::vector<Ancestor> Ancestors(int64_t id) const;
  //! The is_a path from `a` up to `b` (empty when a == b), or nullopt when a
  //! is not a kind of b.
  std::optional<std::vector<Relation>> IsA(int64_t a, int64_t b) const;
  //! related_to edges touching `id`, in either direction.
  std::vector<Relation> RelatedTo(int64_t id) const;

  //! The heaviest path from `from` to `to` that walks is_a edges upwards
  //! (child to parent) and related_to edges either way, or nullopt when none
  //! has a positive weight. Weight 1 and an empty path when from == to. The
  //! best path, not the shortest: "forest is_a nature (0.3)" loses to
  //! "forest is_a woods (0.9) is_a nature (0.9)", 0.81. Edge weights are at
  //! most 1, so a longer path never weighs more than its prefix (Dijkstra
  //! over products). Ties: the path with fewer edges, then lower edge ids.
  std::optional<WeightedPath> BestPath(int64_t from, int64_t to) const;

  //! "park is_a nature (alice) is_a outdoor (kenning)": a path for
  //! explanations; an edge whose weight is not 1 shows it ("park related_to
  //! nature (alice, 0.5)").
  std::string DescribePath(const std::vector<Relation>& path) const;

 private:
  std::string NameOf(int64_t id) const;

  std::vector<Concept> concepts_;
  std::vector<Relation> relations_;
  std::unordered_map<int64_t, size_t> concept_index_;  // id -> position in concepts_
  std::unordered_map<std::string, int64_t> names_;     // normalized name/alias -> id
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_KNOWLEDGE_GRAPH_H_
