#include "ontology/default_graph.h"

#include <fstream>
#include <sstream>
#include <unordered_map>

namespace kenning::ontology {
namespace {

// "/b/basketball_court/indoor" -> words {"basketball court", "indoor"}.
std::vector<std::string> LabelParts(const std::string& label) {
  std::vector<std::string> parts;
  std::stringstream in(label);
  for (std::string part; std::getline(in, part, '/');) {
    if (part.empty()) continue;
    for (char& c : part) {
      if (c == '_') c = ' ';
    }
    parts.push_back(part);
  }
  if (!parts.empty() && parts.front().size() == 1) parts.erase(parts.begin());  // "/a/"
  return parts;
}

StatusOr<std::vector<std::pair<std::string, int>>> ReadLabelFile(
    const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return NotFoundError("cannot open '" + path.string() + "'");
  std::vector<std::pair<std::string, int>> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    std::istringstream fields(line);
    std::string label;
    int value = 0;
    if (!(fields >> label >> value) || label.front() != '/') {
      return DataLossError(path.string() + ":" + std::to_string(number) +
                           ": expected '/x/label NUMBER'");
    }
    out.emplace_back(label, value);
  }
  return out;
}

}  // namespace

StatusOr<std::vector<Places365Category>> ReadPlaces365(const std::filesystem::path& folder) {
  KENNING_ASSIGN_OR_RETURN(auto categories, ReadLabelFile(folder / "categories_places365.txt"));
  KENNING_ASSIGN_OR_RETURN(auto io, ReadLabelFile(folder / "IO_places365.txt"));
  std::unordered_map<std::string, int> io_by_label(io.begin(), io.end());
  std::vector<Places365Category> out;
  for (const auto& [label, index] : categories) {
    auto it = io_by_label.find(label);
    if (it == io_by_label.end() || (it->second != 1 && it->second != 2)) {
      return DataLossError("IO_places365.txt has no indoor (1) / outdoor (2) label for " + label);
    }
    std::vector<std::string> parts = LabelParts(label);
    if (parts.empty()) return DataLossError("empty Places365 label '" + label + "'");
    Places365Category c;
    c.label = label;
    c.index = index;
    c.name = parts[0];
    c.phrase = parts[0];
    for (size_t i = 1; i < parts.size(); ++i) {
      c.name += (i == 1 ? " (" : ", ") + parts[i];
      c.phrase += " " + parts[i];
    }
    if (parts.size() > 1) c.name += ")";
    c.indoor = it->second == 1;
    out.push_back(std::move(c));
  }
  return out;
}

StatusOr<std::vector<ConceptDraft>> DefaultConcepts(
    const std::optional<std::filesystem::path>& places365, std::vector<NamedRelation>* relations) {
  std::vector<ConceptDraft> concepts = {
      {"indoor", "indoor", {"inside", "interior"}, ConceptKind::kEnvironment},
      {"outdoor", "outdoor", {"outside"}, ConceptKind::kEnvironment},
      {"outdoor natural", "nature", {"nature", "natural"}, ConceptKind::kEnvironment},
      {"outdoor man-made", "urban", {"man-made", "urban"}, ConceptKind::kEnvironment},
  };
  relations->push_back({"outdoor natural", "outdoor", RelationType::kIsA, std::nullopt});
  relations->push_back({"outdoor man-made", "outdoor", RelationType::kIsA, std::nullopt});
  if (places365) {
    KENNING_ASSIGN_OR_RETURN(auto categories, ReadPlaces365(*places365));
    for (const Places365Category& c : categories) {
      concepts.push_back({c.name, c.phrase, {}, ConceptKind::kEnvironment});
      relations->push_back(
          {c.name, c.indoor ? "indoor" : "outdoor", RelationType::kIsA, std::nullopt});
    }
  }
  return concepts;
}

StatusOr<MergeResult> SeedDefaultGraph(Store& store,
                                       const std::optional<std::filesystem::path>& places365,
                                       const Actor& actor) {
  std::vector<NamedRelation> relations;
  KENNING_ASSIGN_OR_RETURN(auto concepts, DefaultConcepts(places365, &relations));
  return store.MergeGraph(concepts, relations, actor);
}

}  // namespace kenning::ontology
