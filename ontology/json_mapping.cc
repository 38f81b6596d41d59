#include "ontology/json_mapping.h"

#include <type_traits>

namespace kenning::ontology {
namespace {

using nlohmann::json;

json OptionalNumber(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

// Reads a field of a JSON object with a type check and a message naming it.
class FieldReader {
 public:
  FieldReader(const json& j, std::string_view what) : j_(j), what_(what) {
    if (!j_.is_object()) Fail("", "an object");
  }
  template <typename T>
  void Get(const char* key, T* out) {
    if (!status_.ok()) return;
    auto it = j_.find(key);
    if (it == j_.end()) return Fail(key, "present");
    // get<int64_t>() converts a float such as 1e300 without a check (UB).
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      if (!it->is_number_integer()) return Fail(key, "an integer");
    }
    try {
      *out = it->template get<T>();
    } catch (const json::exception&) {
      Fail(key, "of the right type");
    }
  }
  void Get(const char* key, std::optional<double>* out) {
    if (!status_.ok()) return;
    auto it = j_.find(key);
    if (it == j_.end() || it->is_null()) {
      *out = std::nullopt;
    } else if (it->is_number()) {
      *out = it->get<double>();
    } else {
      Fail(key, "a number or null");
    }
  }
  template <typename T, typename Parse>
  void GetEnum(const char* key, T* out, Parse parse) {
    std::string name;
    Get(key, &name);
    if (!status_.ok()) return;
    auto parsed = parse(name);
    if (!parsed.ok()) {
      status_ = parsed.status().WithContext(std::string(what_));
      return;
    }
    *out = *parsed;
  }
  const Status& status() const { return status_; }

 private:
  void Fail(std::string_view key, std::string_view expectation) {
    if (!status_.ok()) return;
    status_ = InvalidArgumentError(std::string(what_) +
                                   (key.empty() ? "" : " field '" + std::string(key) + "'") +
                                   " must be " + std::string(expectation));
  }
  const json& j_;
  std::string_view what_;
  Status status_;
};

}  // namespace

json ToJson(const Skill& s) {
  return {{"id", s.id},
          {"name", s.name},
          {"description", s.description},
          {"created_by", s.created_by},
          {"created_at", s.created_at},
          {"settings", ToJson(s.settings)},
          {"version", s.version}};
}

json ToJson(const SkillSettings& s) {
  return {{"known_threshold", OptionalNumber(s.known_threshold)},
          {"expert_threshold", OptionalNumber(s.expert_threshold)},
          {"continue_weight", OptionalNumber(s.continue_weight)},
          {"prompt_timeout_s", s.prompt_timeout_s ? json(*s.prompt_timeout_s) : json(nullptr)},
          {"fallback", s.fallback ? json(FallbackActionName(*s.fallback)) : json(nullptr)}};
}

json ToJson(const Concept& c) {
  return {{"id", c.id},
          {"name", c.name},
          {"phrase", c.phrase},
          {"aliases", c.aliases},
          {"kind", ConceptKindName(c.kind)},
          {"created_by", c.created_by},
          {"created_at", c.created_at}};
}

json ToJson(const Relation& r) {
  return {{"id", r.id},
          {"from", r.from},
          {"to", r.to},
          {"type", RelationTypeName(r.type)},
          {"weight", OptionalNumber(r.weight)},
          {"author", r.author},
          {"created_at", r.created_at}};
}

json ToJson(const CompetenceStatement& s) {
  return {{"id", s.id},
          {"polarity", PolarityName(s.polarity)},
          {"concept", s.concept_text},
          {"skill", s.skill},
          {"weight", OptionalNumber(s.weight)},
          {"note", s.note},
          {"source_text", s.source_text},
          {"author", s.author},
          {"updated_by", s.updated_by},
          {"created_at", s.created_at},
          {"updated_at", s.updated_at},
          {"version", s.version},
          {"deleted", s.deleted}};
}

Status FromJson(const json& j, Skill* out) {
  FieldReader r(j, "skill");
  r.Get("id", &out->id);
  r.Get("name", &out->name);
  r.Get("description", &out->description);
  r.Get("created_by", &out->created_by);
  r.Get("created_at", &out->created_at);
  KENNING_RETURN_IF_ERROR(r.status());
  // Files from before skills had settings have neither field.
  if (j.contains("version")) {
    r.Get("version", &out->version);
    KENNING_RETURN_IF_ERROR(r.status());
  }
  if (j.contains("settings")) {
    KENNING_RETURN_IF_ERROR(
        FromJson(j["settings"], &out->settings).WithContext("skill '" + out->name + "'"));
  }
  return Status::Ok();
}

Status FromJson(const json& j, SkillSettings* out) {
  if (!j.is_object()) return InvalidArgumentError("settings must be a JSON object");
  SkillSettings s = *out;
  for (const auto& [key, value] : j.items()) {
    std::optional<double>* number = key == "known_threshold"    ? &s.known_threshold
                                    : key == "expert_threshold" ? &s.expert_threshold
                                    : key == "continue_weight"  ? &s.continue_weight
                                                                : nullptr;
    if (number != nullptr) {
      if (!value.is_null() && !value.is_number()) {
        return InvalidArgumentError("setting '" + key + "' must be a number or null");
      }
      *number = value.is_null() ? std::nullopt : std::optional<double>(value.get<double>());
    } else if (key == "prompt_timeout_s") {
      if (!value.is_null() && !value.is_number_integer()) {
        return InvalidArgumentError("setting 'prompt_timeout_s' must be whole seconds or null");
      }
      s.prompt_timeout_s =
          value.is_null() ? std::nullopt : std::optional<int64_t>(value.get<int64_t>());
    } else if (key == "fallback") {
      if (value.is_null()) {
        s.fallback.reset();
      } else if (!value.is_string()) {
        return InvalidArgumentError(
            "setting 'fallback' must be request_assistance, continue or null");
      } else {
        KENNING_ASSIGN_OR_RETURN(s.fallback, ParseFallbackAction(value.get<std::string>()));
      }
    } else {
      return InvalidArgumentError("unknown setting '" + key +
                                  "'; the settings are known_threshold, expert_threshold, "
                                  "continue_weight, prompt_timeout_s, fallback");
    }
  }
  KENNING_RETURN_IF_ERROR(ValidateSkillSettings(s));
  *out = s;
  return Status::Ok();
}

Status FromJson(const json& j, Concept* out) {
  FieldReader r(j, "concept");
  r.Get("id", &out->id);
  r.Get("name", &out->name);
  r.Get("phrase", &out->phrase);
  r.Get("aliases", &out->aliases);
  r.GetEnum("kind", &out->kind, ParseConceptKind);
  r.Get("created_by", &out->created_by);
  r.Get("created_at", &out->created_at);
  return r.status();
}

Status FromJson(const json& j, Relation* out) {
  FieldReader r(j, "relation");
  r.Get("id", &out->id);
  r.Get("from", &out->from);
  r.Get("to", &out->to);
  r.GetEnum("type", &out->type, ParseRelationType);
  r.Get("weight", &out->weight);
  r.Get("author", &out->author);
  r.Get("created_at", &out->created_at);
  return r.status();
}

Status FromJson(const json& j, CompetenceStatement* out) {
  FieldReader r(j, "statement");
  r.Get("id", &out->id);
  r.GetEnum("polarity", &out->polarity, ParsePolarity);
  r.Get("concept", &out->concept_text);
  r.Get("skill", &out->skill);
  r.Get("weight", &out->weight);
  r.Get("note", &out->note);
  r.Get("source_text", &out->source_text);
  r.Get("author", &out->author);
  r.Get("updated_by", &out->updated_by);
  r.Get("created_at", &out->created_at);
  r.Get("updated_at", &out->updated_at);
  r.Get("version", &out->version);
  r.Get("deleted", &out->deleted);
  return r.status();
}

std::string DumpJson(const json& j, int indent) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

namespace {

// Refuses nesting deeper than max_depth before nlohmann (which recurses per
// level) sees the text.
Status CheckDepth(std::string_view text, std::string_view what, int max_depth) {
  int depth = 0;
  bool in_string = false;
  bool escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        return InvalidArgumentError(std::string(what) + " nests deeper than " +
                                    std::to_string(max_depth) + " levels");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<json> ParseJson(std::string_view text, std::string_view what, int max_depth) {
  KENNING_RETURN_IF_ERROR(CheckDepth(text, what, max_depth));
  json parsed = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (parsed.is_discarded()) {
    return InvalidArgumentError(std::string(what) + " is not valid JSON");
  }
  return parsed;
}

Status CheckJsonObject(std::string_view text, std::string_view what, int max_depth) {
  KENNING_RETURN_IF_ERROR(CheckDepth(text, what, max_depth));
  if (!json::accept(text)) return InvalidArgumentError(std::string(what) + " is not valid JSON");
  const size_t first = text.find_first_not_of(" \t\n\r");
  if (text[first] != '{') return InvalidArgumentError(std::string(what) + " is not a JSON object");
  return Status::Ok();
}

std::string BeforeAfter(const json& before, const json& after) {
  return DumpJson(json{{"before", before}, {"after", after}});
}

}  // namespace kenning::ontology
