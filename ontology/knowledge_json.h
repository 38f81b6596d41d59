#ifndef KENNING_ONTOLOGY_KNOWLEDGE_JSON_H_
#define KENNING_ONTOLOGY_KNOWLEDGE_JSON_H_

// The knowledge file: one JSON object
//   {"format": "kenning-knowledge", "version": 1,
//    "skills": [...], "concepts": [...], "relations": [...], "statements": [...]}
// with every field of the domain types (ids, authors, times, versions), so
// export -> import -> export reproduces the same file byte for byte.

#include <filesystem>
#include <string>
#include <string_view>

#include "base/status_or.h"
#include "ontology/knowledge.h"

namespace kenning::ontology {

//! Pretty-printed (2-space indent) JSON text with a trailing newline.
std::string KnowledgeToJson(const Knowledge& knowledge);
//! InvalidArgument naming the offending entry for a malformed file.
StatusOr<Knowledge> KnowledgeFromJson(std::string_view text);

Status WriteKnowledgeFile(const std::filesystem::path& path, const Knowledge& knowledge);
StatusOr<Knowledge> ReadKnowledgeFile(const std::filesystem::path& path);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_KNOWLEDGE_JSON_H_
