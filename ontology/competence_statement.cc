#include "ontology/competence_statement.h"

#include "ontology/concept.h"

namespace kenning::ontology {

std::string_view PolarityName(Polarity polarity) {
  return polarity == Polarity::kCompetent ? "competent" : "not_competent";
}

StatusOr<Polarity> ParsePolarity(std::string_view name) {
  std::string key = NormalizeName(name);
  if (key == "competent") return Polarity::kCompetent;
  if (key == "not_competent" || key == "not competent" || key == "incompetent") {
    return Polarity::kNotCompetent;
  }
  return InvalidArgumentError("unknown polarity '" + std::string(name) +
                              "'; use 'competent' or 'not_competent'");
}

}  // namespace kenning::ontology
