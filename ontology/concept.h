#ifndef KENNING_ONTOLOGY_CONCEPT_H_
#define KENNING_ONTOLOGY_CONCEPT_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/status_or.h"

namespace kenning::ontology {

//! What a concept stands for. A reference environment ("forest" of scene15)
//! is a concept too, so experts can relate it ("park is_a nature").
enum class ConceptKind { kEnvironment, kReference };

std::string_view ConceptKindName(ConceptKind kind);  //!< "environment" / "reference"
StatusOr<ConceptKind> ParseConceptKind(std::string_view name);

//! A named environment concept ("nature", "lab room"). `name` is unique
//! (case-insensitive) among names and aliases of all concepts; `phrase` is the
//! text reasoning/ embeds in the semantic space (often the name itself).
struct Concept {
  int64_t id = 0;
  std::string name;
  std::string phrase;
  std::vector<std::string> aliases;  //!< other names experts may write, in order
  ConceptKind kind = ConceptKind::kEnvironment;
  std::string created_by;
  std::string created_at;  //!< UTC ISO-8601 with ms (ontology/clock.h)

  friend bool operator==(const Concept&, const Concept&) = default;
};

//! The editable fields of a concept; an empty phrase means "use the name".
struct ConceptDraft {
  std::string name;
  std::string phrase;
  std::vector<std::string> aliases;
  ConceptKind kind = ConceptKind::kEnvironment;
};

//! is_a is a taxonomy edge (forest is_a nature) and must stay acyclic;
//! related_to is a symmetric association with an optional weight.
enum class RelationType { kIsA, kRelatedTo };

std::string_view RelationTypeName(RelationType type);  //!< "is_a" / "related_to"
StatusOr<RelationType> ParseRelationType(std::string_view name);

//! A directed edge `from` --type--> `to` between concept ids, with who stated it.
struct Relation {
  int64_t id = 0;
  int64_t from = 0;
  int64_t to = 0;
  RelationType type = RelationType::kIsA;
  std::optional<double> weight;  //!< in [0, 1] when given
  std::string author;
  std::string created_at;

  friend bool operator==(const Relation&, const Relation&) = default;
};

struct RelationDraft {
  int64_t from = 0;
  int64_t to = 0;
  RelationType type = RelationType::kIsA;
  std::optional<double> weight;
};

//! Lower-cases ASCII and collapses runs of white space to one space, trimming
//! both ends: the key under which names and aliases are compared.
std::string NormalizeName(std::string_view text);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_CONCEPT_H_
