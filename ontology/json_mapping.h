#ifndef KENNING_ONTOLOGY_JSON_MAPPING_H_
#define KENNING_ONTOLOGY_JSON_MAPPING_H_

// Internal to ontology/: JSON forms of the domain types, shared by the
// knowledge file format and the audit details. Public headers never include
// this file, so nlohmann::json stays a private dependency of the layer.

#include <nlohmann/json.hpp>

#include "base/status_or.h"
#include "ontology/competence_statement.h"
#include "ontology/concept.h"
#include "ontology/skill.h"

namespace kenning::ontology {

nlohmann::json ToJson(const Skill& skill);
//! Every setting, null where unset.
nlohmann::json ToJson(const SkillSettings& settings);
nlohmann::json ToJson(const Concept& concept_value);
nlohmann::json ToJson(const Relation& relation);
nlohmann::json ToJson(const CompetenceStatement& statement);

//! Each reads the object written by ToJson; InvalidArgument naming the
//! missing or mistyped field otherwise.
Status FromJson(const nlohmann::json& j, Skill* out);
//! An object of settings (any subset; null unsets); InvalidArgument names an
//! unknown key, a mistyped value or one ValidateSkillSettings refuses.
Status FromJson(const nlohmann::json& j, SkillSettings* out);
Status FromJson(const nlohmann::json& j, Concept* out);
Status FromJson(const nlohmann::json& j, Relation* out);
Status FromJson(const nlohmann::json& j, CompetenceStatement* out);

//! Compact text; invalid UTF-8 in strings is replaced (U+FFFD), never thrown.
std::string DumpJson(const nlohmann::json& j, int indent = -1);

//! Parses text, refusing nesting deeper than `max_depth` (nlohmann 3.11
//! recurses per level) and malformed JSON with InvalidArgument naming `what`.
StatusOr<nlohmann::json> ParseJson(std::string_view text, std::string_view what,
                                   int max_depth = 32);

//! Whether text is one JSON object, by the rules of ParseJson, without
//! building it. The store checks every audit row's details this way: on an
//! assessment's row it takes two thirds of ParseJson's time
//! (bench/decode_bench BM_AuditDetails*).
Status CheckJsonObject(std::string_view text, std::string_view what, int max_depth = 32);

//! {"before": before, "after": after} as compact text (audit details).
std::string BeforeAfter(const nlohmann::json& before, const nlohmann::json& after);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_JSON_MAPPING_H_
