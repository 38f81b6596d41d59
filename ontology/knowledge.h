#ifndef KENNING_ONTOLOGY_KNOWLEDGE_H_
#define KENNING_ONTOLOGY_KNOWLEDGE_H_

#include <vector>

#include "ontology/competence_statement.h"
#include "ontology/concept.h"
#include "ontology/skill.h"

namespace kenning::ontology {

//! Everything experts maintain, as stored: skills, concepts, relations and
//! statements (soft-deleted ones included), each ordered by id. The unit of
//! knowledge import and export.
struct Knowledge {
  std::vector<Skill> skills;
  std::vector<Concept> concepts;
  std::vector<Relation> relations;
  std::vector<CompetenceStatement> statements;

  friend bool operator==(const Knowledge&, const Knowledge&) = default;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_KNOWLEDGE_H_
