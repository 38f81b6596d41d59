#include "server/knowledge_body.h"

#include <charconv>
#include <string_view>

#include "ontology/statement_parser.h"
#include "server/json_body.h"
#include "server/knowledge_json.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

[[noreturn]] void Invalid(const std::string& field, const std::string& detail) {
  throw Problem(400, "invalid-input", detail, field);
}

std::string Bounded(std::string value, const char* field, size_t max) {
  if (value.size() > max) {
    Invalid(field,
            std::string("field '") + field + "' is longer than " + std::to_string(max) + " bytes");
  }
  return value;
}

std::optional<double> Weight(const json& body) {
  std::optional<double> w = OptionalNumber(body, "weight");
  if (w && !(*w >= 0.0 && *w <= 1.0)) Invalid("weight", "field 'weight' must be in [0, 1]");
  return w;
}

// The forms the parser accepts, one a line, without the examples line.
json AcceptedForms() {
  json forms = json::array();
  std::string_view all = ontology::AcceptedStatementForms();
  while (!all.empty()) {
    size_t end = all.find('\n');
    std::string_view line = all.substr(0, end);
    all = end == std::string_view::npos ? std::string_view() : all.substr(end + 1);
    line.remove_prefix(std::min(line.find_first_not_of(' '), line.size()));
    if (!line.empty() && line.rfind("e.g.", 0) != 0) forms.push_back(std::string(line));
  }
  return forms;
}

ontology::StatementDraft ParsedDraft(const std::string& text) {
  auto parsed = ontology::ParseStatement(text);
  if (!parsed.ok()) {
    const std::string& message = parsed.status().message();
    throw ExtendedProblem(
        Problem(422, "unparseable-statement", message.substr(0, message.find('\n')), "text"),
        {{"accepted_forms", AcceptedForms()}});
  }
  ontology::StatementDraft draft;
  draft.polarity = parsed->polarity;
  draft.concept_text = parsed->concept_text;
  draft.skill = parsed->skill;
  draft.source_text = text;
  return draft;
}

ontology::StatementDraft FieldsDraft(const json& body) {
  ontology::StatementDraft draft;
  auto polarity = ontology::ParsePolarity(RequiredString(body, "polarity"));
  Check(polarity.status(), "polarity");
  draft.polarity = *polarity;
  draft.concept_text = Bounded(RequiredString(body, "concept"), "concept", kMaxName);
  if (ontology::NormalizeName(draft.concept_text).empty()) {
    Invalid("concept", "field 'concept' must name a concept, e.g. 'nature'");
  }
  return draft;
}

}  // namespace

ontology::StatementDraft StatementBody(const json& body) {
  std::optional<std::string> text = OptionalString(body, "text");
  const bool fields = body.contains("polarity") || body.contains("concept");
  if (text && fields) {
    Invalid("text", "send either 'text' (a sentence) or 'polarity' and 'concept', not both");
  }
  if (!text && !fields) {
    Invalid("text",
            "send 'text' (a sentence such as \"not competent in nature\") or "
            "'polarity' and 'concept'");
  }
  ontology::StatementDraft draft =
      text ? ParsedDraft(Bounded(*text, "text", kMaxStatementText)) : FieldsDraft(body);
  if (auto skill = OptionalString(body, "skill")) draft.skill = Bounded(*skill, "skill", kMaxName);
  draft.weight = Weight(body);
  draft.note = Bounded(OptionalString(body, "note").value_or(""), "note", kMaxNote);
  return draft;
}

int64_t ExpectedVersion(const HttpRequest& request, const json* body, std::string_view what) {
  if (body != nullptr) {
    if (auto v = OptionalInt(*body, "version")) {
      if (*v < 1) Invalid("version", "field 'version' must be a positive integer");
      return *v;
    }
  }
  if (request.Query("version")) return QueryInt(request, "version", 0, 1, INT64_MAX);
  const std::string if_match = request.Header("If-Match");  // Header returns a copy
  std::string_view tag = if_match;
  if (tag.empty()) {
    throw Problem(428, "precondition-required",
                  "say which version you edit: \"version\" in the body, ?version=N or "
                  "If-Match: \"N\" (read the " +
                      std::string(what) + " for its version)");
  }
  if (tag.rfind("W/", 0) == 0) tag.remove_prefix(2);
  if (tag.size() >= 2 && tag.front() == '"' && tag.back() == '"')
    tag = tag.substr(1, tag.size() - 2);
  int64_t v = 0;
  auto [end, ec] = std::from_chars(tag.data(), tag.data() + tag.size(), v);
  if (ec != std::errc() || end != tag.data() + tag.size() || v < 1) {
    Invalid("If-Match",
            "header If-Match must be a " + std::string(what) + " version such as \"3\"");
  }
  return v;
}

ontology::ConceptDraft ConceptBody(const json& body) {
  ontology::ConceptDraft draft;
  draft.name = Bounded(RequiredString(body, "name"), "name", kMaxName);
  if (ontology::NormalizeName(draft.name).empty()) Invalid("name", "field 'name' is empty");
  draft.phrase = Bounded(OptionalString(body, "phrase").value_or(""), "phrase", kMaxName);
  if (auto it = body.find("aliases"); it != body.end() && !it->is_null()) {
    if (!it->is_array() || it->size() > 100) {
      Invalid("aliases", "field 'aliases' must be an array of at most 100 strings");
    }
    for (const json& a : *it) {
      if (!a.is_string()) Invalid("aliases", "field 'aliases' must hold strings only");
      draft.aliases.push_back(Bounded(a.get<std::string>(), "aliases", kMaxName));
    }
  }
  if (auto kind = OptionalString(body, "kind")) {
    auto parsed = ontology::ParseConceptKind(*kind);
    Check(parsed.status(), "kind");
    draft.kind = *parsed;
  }
  return draft;
}

ontology::RelationDraft RelationBody(const json& body, int64_t from,
                                     const ontology::KnowledgeGraph& graph) {
  ontology::RelationDraft draft;
  draft.from = from;
  auto type = ontology::ParseRelationType(RequiredString(body, "type"));
  Check(type.status(), "type");
  draft.type = *type;
  auto to = body.find("to");
  if (to == body.end() || !(to->is_number_integer() || to->is_string())) {
    Invalid("to", "field 'to' must be a concept id or name");
  }
  const ontology::Concept* target =
      to->is_string() ? graph.Find(to->get<std::string>()) : graph.Get(to->get<int64_t>());
  if (target == nullptr) {
    throw Problem(404, "not-found", "no concept " + to->dump() + "; create it first", "to");
  }
  draft.to = target->id;
  draft.weight = Weight(body);
  return draft;
}

void CheckEdit(const Status& status, const std::string& field) {
  if (status.code() == StatusCode::kFailedPrecondition) {
    throw Problem(409, "conflict", status.message(), field);
  }
  Check(status, field);
}

}  // namespace kenning::server
