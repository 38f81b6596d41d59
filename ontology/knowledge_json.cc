#include "ontology/knowledge_json.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ontology/json_mapping.h"

namespace kenning::ontology {
namespace {

using nlohmann::json;

constexpr char kFormat[] = "kenning-knowledge";
constexpr int kFormatVersion = 1;

template <typename T>
json ArrayOf(const std::vector<T>& items) {
  json out = json::array();
  for (const T& item : items) out.push_back(ToJson(item));
  return out;
}

template <typename T>
Status ReadArray(const json& root, const char* key, std::vector<T>* out) {
  auto it = root.find(key);
  if (it == root.end()) return Status::Ok();  // an absent section is empty
  if (!it->is_array()) {
    return InvalidArgumentError(std::string("knowledge file: '") + key + "' must be an array");
  }
  for (size_t i = 0; i < it->size(); ++i) {
    T item;
    Status status = FromJson((*it)[i], &item);
    if (!status.ok()) {
      return status.WithContext(std::string("knowledge file: ") + key + "[" + std::to_string(i) +
                                "]");
    }
    out->push_back(std::move(item));
  }
  return Status::Ok();
}

}  // namespace

std::string KnowledgeToJson(const Knowledge& k) {
  json root = {{"format", kFormat},
               {"version", kFormatVersion},
               {"skills", ArrayOf(k.skills)},
               {"concepts", ArrayOf(k.concepts)},
               {"relations", ArrayOf(k.relations)},
               {"statements", ArrayOf(k.statements)}};
  return DumpJson(root, 2) + "\n";
}

StatusOr<Knowledge> KnowledgeFromJson(std::string_view text) {
  KENNING_ASSIGN_OR_RETURN(json root, ParseJson(text, "the knowledge file"));
  // find + compare, not value(): value() throws for a member of another type.
  if (!root.is_object() || root.find("format") == root.end() || root["format"] != kFormat) {
    return InvalidArgumentError(
        "not a kenning knowledge file: expected an object with \"format\": \"kenning-knowledge\" "
        "(write one with 'kenning knowledge export')");
  }
  if (root.find("version") == root.end() || root["version"] != kFormatVersion) {
    return InvalidArgumentError("unsupported knowledge file version; this kenning reads version " +
                                std::to_string(kFormatVersion));
  }
  Knowledge k;
  KENNING_RETURN_IF_ERROR(ReadArray(root, "skills", &k.skills));
  KENNING_RETURN_IF_ERROR(ReadArray(root, "concepts", &k.concepts));
  KENNING_RETURN_IF_ERROR(ReadArray(root, "relations", &k.relations));
  KENNING_RETURN_IF_ERROR(ReadArray(root, "statements", &k.statements));
  return k;
}

Status WriteKnowledgeFile(const std::filesystem::path& path, const Knowledge& knowledge) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    return FailedPreconditionError("cannot write '" + path.string() + "': " + std::strerror(errno));
  }
  out << KnowledgeToJson(knowledge);
  out.close();
  if (!out) return InternalError("writing '" + path.string() + "' failed");
  return Status::Ok();
}

StatusOr<Knowledge> ReadKnowledgeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return NotFoundError("cannot open '" + path.string() + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  auto knowledge = KnowledgeFromJson(text.str());
  if (!knowledge.ok()) return knowledge.status().WithContext(path.string());
  return knowledge;
}

}  // namespace kenning::ontology
