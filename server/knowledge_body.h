#ifndef KENNING_SERVER_KNOWLEDGE_BODY_H_
#define KENNING_SERVER_KNOWLEDGE_BODY_H_

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "base/status.h"
#include "ontology/competence_statement.h"
#include "ontology/concept.h"
#include "ontology/knowledge_graph.h"
#include "server/http.h"

namespace kenning::server {

//! Longest statement sentence, concept text, note and name accepted, bytes.
inline constexpr size_t kMaxStatementText = 1000;
inline constexpr size_t kMaxNote = 4000;
inline constexpr size_t kMaxName = 200;

//! A statement from a request body, in either form: {"text", "skill"?} (the
//! sentence is parsed; "skill" overrides the one it names) or {"polarity",
//! "concept", "skill"?}; both take "weight"? in [0, 1] and "note"?. Throws
//! 400 naming the field, or an ExtendedProblem 422 "unparseable-statement"
//! carrying `accepted_forms` when the sentence matches no form.
ontology::StatementDraft StatementBody(const nlohmann::json& body);

//! The version an edit is based on: the body's "version" (`body` may be
//! null), else the "version" query parameter, else an `If-Match: "<n>"`
//! header. Throws 400 for a malformed one, 428 "precondition-required"
//! when none is given; both name `what` is edited ("statement", "skill").
int64_t ExpectedVersion(const HttpRequest& request, const nlohmann::json* body,
                        std::string_view what = "statement");

//! {"name", "phrase"?, "aliases"?, "kind"?}; throws 400 naming the field.
ontology::ConceptDraft ConceptBody(const nlohmann::json& body);

//! {"type", "to": <id or name>, "weight"?} for an edge from `from`, with
//! `to` resolved in `graph`. Throws 400 naming the field, 404 for an
//! unknown "to".
ontology::RelationDraft RelationBody(const nlohmann::json& body, int64_t from,
                                     const ontology::KnowledgeGraph& graph);

//! Like Check, but a failed precondition of a knowledge edit (a concept
//! still related, a statement already deleted) is 409 "conflict".
void CheckEdit(const Status& status, const std::string& field = "");

}  // namespace kenning::server

#endif  // KENNING_SERVER_KNOWLEDGE_BODY_H_
