#ifndef KENNING_ONTOLOGY_TURTLE_EXPORT_H_
#define KENNING_ONTOLOGY_TURTLE_EXPORT_H_

// Knowledge as RDF 1.1 Turtle, for ontology tools (Protégé, rapper, rdflib).
//
// Namespace kn: <https://w3id.org/kenning/ns#> for the vocabulary; resources
// <https://w3id.org/kenning/{concept,relation,skill,statement}/ID>.
// - A concept is `a rdfs:Class, kn:Concept` with rdfs:label (its name),
//   kn:phrase, kn:kind ("environment"/"reference"), kn:alias (one per alias),
//   dcterms:creator and dcterms:created.
// - is_a is rdfs:subClassOf between the concepts; related_to is kn:relatedTo.
//   Each relation is also a resource `a kn:Relation` with kn:from, kn:to,
//   kn:relationType, dcterms:creator, dcterms:created and kn:weight when set,
//   so who stated an edge survives the export.
// - A skill is `a kn:Skill` with rdfs:label, rdfs:comment, creator, created.
// - A statement is `a kn:CompetenceStatement` with kn:polarity, kn:concept
//   (the expert's words), kn:skill (the skill name), kn:version, kn:deleted,
//   dcterms:creator/created/modified, kn:updatedBy, and kn:weight, kn:note,
//   kn:sourceText when present.
// Literals are escaped per the Turtle grammar (ECHAR, \uXXXX for other
// control characters; invalid UTF-8 becomes U+FFFD).

#include <string>
#include <string_view>

#include "ontology/knowledge.h"

namespace kenning::ontology {

std::string KnowledgeToTurtle(const Knowledge& knowledge);

//! A Turtle string literal with quotes: "a \"b\"\n".
std::string TurtleLiteral(std::string_view text);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_TURTLE_EXPORT_H_
