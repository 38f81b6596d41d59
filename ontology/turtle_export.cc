#include "ontology/turtle_export.h"

#include <cstdio>

namespace kenning::ontology {
namespace {

// Length of the valid UTF-8 sequence at text[i], or 0 when it is invalid.
size_t Utf8Length(std::string_view text, size_t i) {
  auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  unsigned char c = byte(i);
  size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  }
  if (n == 2 && c < 0xC2) return 0;  // overlong
  if (n == 3 && c == 0xE0 && byte(i + 1) < 0xA0) return 0;
  if (n == 3 && c == 0xED && byte(i + 1) >= 0xA0) return 0;  // surrogates
  if (n == 4 &&
      (c > 0xF4 || (c == 0xF0 && byte(i + 1) < 0x90) || (c == 0xF4 && byte(i + 1) >= 0x90))) {
    return 0;
  }
  return n;
}

std::string Double(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", v);
  return "\"" + std::string(buffer) + "\"^^xsd:double";
}

std::string DateTime(const std::string& t) { return TurtleLiteral(t) + "^^xsd:dateTime"; }

// Writes "subject p1 o1 ;\n  p2 o2 ... .\n".
class Subject {
 public:
  Subject(std::string* out, std::string subject) : out_(out) { *out_ += subject; }
  Subject& Add(std::string_view predicate, const std::string& object) {
    *out_ += first_ ? " " : " ;\n    ";
    first_ = false;
    *out_ += predicate;
    *out_ += " ";
    *out_ += object;
    return *this;
  }
  ~Subject() { *out_ += " .\n"; }

 private:
  std::string* out_;
  bool first_ = true;
};

std::string ConceptIri(int64_t id) { return "kc:c" + std::to_string(id); }

}  // namespace

std::string TurtleLiteral(std::string_view text) {
  std::string out = "\"";
  for (size_t i = 0; i < text.size();) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    size_t n = Utf8Length(text, i);
    if (n == 0) {
      out += "\\uFFFD";
      ++i;
      continue;
    }
    if (n > 1) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (c < 0x20 || c == 0x7F) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\u%04X", c);
          out += buffer;
        } else {
          out.push_back(static_cast<char>(c));
        }
    }
    ++i;
  }
  out += "\"";
  return out;
}

std::string KnowledgeToTurtle(const Knowledge& k) {
  std::string out =
      "@prefix kn: <https://w3id.org/kenning/ns#> .\n"
      "@prefix kc: <https://w3id.org/kenning/concept/> .\n"
      "@prefix kr: <https://w3id.org/kenning/relation/> .\n"
      "@prefix kk: <https://w3id.org/kenning/skill/> .\n"
      "@prefix ks: <https://w3id.org/kenning/statement/> .\n"
      "@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n"
      "@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .\n"
      "@prefix dcterms: <http://purl.org/dc/terms/> .\n\n";
  for (const Skill& s : k.skills) {
    Subject(&out, "kk:s" + std::to_string(s.id))
        .Add("a", "kn:Skill")
        .Add("rdfs:label", TurtleLiteral(s.name))
        .Add("rdfs:comment", TurtleLiteral(s.description))
        .Add("dcterms:creator", TurtleLiteral(s.created_by))
        .Add("dcterms:created", DateTime(s.created_at));
  }
  for (const Concept& c : k.concepts) {
    Subject subject(&out, ConceptIri(c.id));
    subject.Add("a", "rdfs:Class, kn:Concept")
        .Add("rdfs:label", TurtleLiteral(c.name))
        .Add("kn:phrase", TurtleLiteral(c.phrase))
        .Add("kn:kind", TurtleLiteral(ConceptKindName(c.kind)));
    for (const std::string& alias : c.aliases) subject.Add("kn:alias", TurtleLiteral(alias));
    subject.Add("dcterms:creator", TurtleLiteral(c.created_by))
        .Add("dcterms:created", DateTime(c.created_at));
  }
  for (const Relation& r : k.relations) {
    bool is_a = r.type == RelationType::kIsA;
    Subject(&out, ConceptIri(r.from))
        .Add(is_a ? "rdfs:subClassOf" : "kn:relatedTo", ConceptIri(r.to));
    Subject node(&out, "kr:r" + std::to_string(r.id));
    node.Add("a", "kn:Relation")
        .Add("kn:from", ConceptIri(r.from))
        .Add("kn:to", ConceptIri(r.to))
        .Add("kn:relationType", TurtleLiteral(RelationTypeName(r.type)))
        .Add("dcterms:creator", TurtleLiteral(r.author))
        .Add("dcterms:created", DateTime(r.created_at));
    if (r.weight) node.Add("kn:weight", Double(*r.weight));
  }
  for (const CompetenceStatement& s : k.statements) {
    Subject node(&out, "ks:s" + std::to_string(s.id));
    node.Add("a", "kn:CompetenceStatement")
        .Add("kn:polarity", TurtleLiteral(PolarityName(s.polarity)))
        .Add("kn:concept", TurtleLiteral(s.concept_text))
        .Add("kn:skill", TurtleLiteral(s.skill))
        .Add("kn:version", "\"" + std::to_string(s.version) + "\"^^xsd:integer")
        .Add("kn:deleted", s.deleted ? "true" : "false")
        .Add("dcterms:creator", TurtleLiteral(s.author))
        .Add("kn:updatedBy", TurtleLiteral(s.updated_by))
        .Add("dcterms:created", DateTime(s.created_at))
        .Add("dcterms:modified", DateTime(s.updated_at));
    if (s.weight) node.Add("kn:weight", Double(*s.weight));
    if (!s.note.empty()) node.Add("kn:note", TurtleLiteral(s.note));
    if (!s.source_text.empty()) node.Add("kn:sourceText", TurtleLiteral(s.source_text));
  }
  return out;
}

}  // namespace kenning::ontology
