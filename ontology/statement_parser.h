#ifndef KENNING_ONTOLOGY_STATEMENT_PARSER_H_
#define KENNING_ONTOLOGY_STATEMENT_PARSER_H_

// Parses the competence statements experts write in plain English.
//
// Accepted forms (case-insensitive; white space is collapsed; trailing
// ". ! ;" are ignored):
//
//   [SUBJECT] [not] competent [at|for SKILL] in CONCEPT
//   [SUBJECT] incompetent [at|for SKILL] in CONCEPT
//   [SUBJECT] can|cannot|can't|can not VERB-PHRASE in CONCEPT
//   [SUBJECT] is able to|is unable to|is not able to VERB-PHRASE in CONCEPT
//
// SUBJECT is optional: "the robot", "this robot", "robot", "it", "i", "we",
// each optionally followed by "is", "am", "are" (or "isn't", "i'm", "it's").
// Examples: "not competent in nature", "The robot is not competent in nature
// environments.", "incompetent in lab rooms", "competent in corridors",
// "can detect people in corridors", "cannot detect people in forests",
// "not competent at person detection in forests".
//
// The skill is the text between "at"/"for" and the first following "in"; for
// the verb forms it is the verb phrase, nominalised when the verb is a known
// perception verb: "detect people" -> "person detection" (detect, recognise,
// recognize, track, classify, segment, localise, localize; a plural object is
// made singular). The concept is the text after that "in", with one leading
// article ("the", "a", "an") dropped and the expert's other words kept
// ("nature environments").

#include <string>
#include <string_view>

#include "base/status_or.h"
#include "ontology/competence_statement.h"

namespace kenning::ontology {

struct ParsedStatement {
  Polarity polarity = Polarity::kNotCompetent;
  std::string concept_text;  //!< lower-case, e.g. "nature environments"
  std::string skill;         //!< empty when the sentence names no skill

  friend bool operator==(const ParsedStatement&, const ParsedStatement&) = default;
};

//! The accepted forms, one per line, for error messages and help texts.
std::string_view AcceptedStatementForms();

//! Parses one sentence; InvalidArgument listing AcceptedStatementForms() when
//! it does not match any form. Pure and thread-safe.
StatusOr<ParsedStatement> ParseStatement(std::string_view text);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_STATEMENT_PARSER_H_
