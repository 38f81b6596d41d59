#include "ontology/concept.h"

#include <cctype>

namespace kenning::ontology {

std::string_view ConceptKindName(ConceptKind kind) {
  return kind == ConceptKind::kReference ? "reference" : "environment";
}

StatusOr<ConceptKind> ParseConceptKind(std::string_view name) {
  if (name == "environment") return ConceptKind::kEnvironment;
  if (name == "reference") return ConceptKind::kReference;
  return InvalidArgumentError("unknown concept kind '" + std::string(name) +
                              "'; use 'environment' or 'reference'");
}

std::string_view RelationTypeName(RelationType type) {
  return type == RelationType::kIsA ? "is_a" : "related_to";
}

StatusOr<RelationType> ParseRelationType(std::string_view name) {
  if (name == "is_a") return RelationType::kIsA;
  if (name == "related_to") return RelationType::kRelatedTo;
  return InvalidArgumentError("unknown relation type '" + std::string(name) +
                              "'; use 'is_a' or 'related_to'");
}

std::string NormalizeName(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  bool pending_space = false;
  for (char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      pending_space = !out.empty();
      continue;
    }
    if (pending_space) out.push_back(' ');
    pending_space = false;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

}  // namespace kenning::ontology
