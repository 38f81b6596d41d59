#ifndef KENNING_ONTOLOGY_COMPETENCE_STATEMENT_H_
#define KENNING_ONTOLOGY_COMPETENCE_STATEMENT_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "base/status_or.h"

namespace kenning::ontology {

enum class Polarity { kCompetent, kNotCompetent };

std::string_view PolarityName(Polarity polarity);  //!< "competent" / "not_competent"
//! Accepts "competent", "not_competent" (also "not competent", "incompetent").
StatusOr<Polarity> ParsePolarity(std::string_view name);

//! What an expert states: a polarity about a concept for a skill. The concept
//! text keeps the expert's words ("nature environments"); reasoning/ embeds it.
struct StatementDraft {
  Polarity polarity = Polarity::kNotCompetent;
  std::string concept_text;
  std::string skill;             //!< empty means kDefaultSkill
  std::optional<double> weight;  //!< in [0, 1] when given
  std::string note;
  std::string source_text;  //!< the sentence it was parsed from, if any
};

//! A stored statement. `version` starts at 1 and grows by one with every
//! update or deletion; edits must name the version they were based on.
struct CompetenceStatement {
  int64_t id = 0;
  Polarity polarity = Polarity::kNotCompetent;
  std::string concept_text;
  std::string skill;
  std::optional<double> weight;
  std::string note;
  std::string source_text;
  std::string author;      //!< who created it
  std::string updated_by;  //!< who made the latest version
  std::string created_at;  //!< UTC ISO-8601 with ms
  std::string updated_at;
  int64_t version = 1;
  bool deleted = false;  //!< soft-deleted: kept, with its history, but not in force

  friend bool operator==(const CompetenceStatement&, const CompetenceStatement&) = default;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_COMPETENCE_STATEMENT_H_
