#include "references/reference_places365.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

namespace kenning::references {
namespace {

struct TableEntry {
  const char* name;
  const char* category;
  const char* phrase;
};

constexpr TableEntry kScene15Table[] = {
    {"insidecity", "/d/downtown", "inside city"},
    {"opencountry", "/f/field/wild", "open country"},
    {"suburb", "/r/residential_neighborhood", "suburb"},
    {"tallbuilding", "/s/skyscraper", "tall building"},
    {"industrial", "/i/industrial_area", "industrial area"},
    {"store", "/g/general_store/indoor", "store"},
};

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// "/l/living_room" → "living_room" (without the one-letter prefix).
std::string_view StripPrefix(std::string_view path) {
  if (path.size() > 3 && path[0] == '/' && path[2] == '/') return path.substr(3);
  return path;
}

std::string Squash(std::string_view s) {
  std::string out;
  for (char c : Lower(s)) {
    if (c != '_' && c != '/' && c != ' ' && c != '-') out += c;
  }
  return out;
}

StatusOr<std::vector<std::pair<std::string, int>>> ReadPairs(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return NotFoundError("cannot open Places365 file " + path.string());
  std::vector<std::pair<std::string, int>> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::string name;
    int value = 0;
    if (!(fields >> name >> value)) {
      return DataLossError(path.string() + ":" + std::to_string(line_no) +
                           ": expected '<category> <number>'");
    }
    out.emplace_back(name, value);
  }
  return out;
}

// The table's phrase; the category's words when they spell the name
// ("living room" for "livingroom"); else the name itself ("forest", not
// "forest broadleaf").
std::string PhraseFor(std::string_view name, const Places365Category& c) {
  for (const TableEntry& t : kScene15Table) {
    if (Lower(name) == t.name) return t.phrase;
  }
  if (Squash(c.words) == Squash(name)) return c.words;
  return DefaultPhrase(name);
}

}  // namespace

std::string DefaultPhrase(std::string_view name) {
  std::string out(name);
  std::replace(out.begin(), out.end(), '_', ' ');
  std::replace(out.begin(), out.end(), '-', ' ');
  return out;
}

StatusOr<Places365Labels> Places365Labels::Load(const std::filesystem::path& categories,
                                                const std::filesystem::path& indoor_outdoor) {
  KENNING_ASSIGN_OR_RETURN(auto names, ReadPairs(categories));
  KENNING_ASSIGN_OR_RETURN(auto io, ReadPairs(indoor_outdoor));
  std::map<std::string, int> io_by_name(io.begin(), io.end());
  Places365Labels labels;
  for (const auto& [path, index] : names) {
    Places365Category c;
    c.path = path;
    std::string words(StripPrefix(path));
    std::replace(words.begin(), words.end(), '_', ' ');
    std::replace(words.begin(), words.end(), '/', ' ');
    c.words = words;
    auto it = io_by_name.find(path);
    if (it != io_by_name.end()) {
      c.kind = it->second == 1 ? SceneKind::kIndoor
                               : (it->second == 2 ? SceneKind::kOutdoor : SceneKind::kUnknown);
    }
    labels.categories_.push_back(std::move(c));
  }
  if (labels.categories_.empty()) {
    return DataLossError("Places365 category file " + categories.string() + " is empty");
  }
  return labels;
}

StatusOr<Places365Labels> Places365Labels::LoadFolder(const std::filesystem::path& folder) {
  return Load(folder / "categories_places365.txt", folder / "IO_places365.txt");
}

const Places365Category* Places365Labels::Match(std::string_view environment_name) const {
  const std::string name = Lower(environment_name);
  auto by_path = [&](std::string_view path) -> const Places365Category* {
    for (const auto& c : categories_) {
      if (c.path == path) return &c;
    }
    return nullptr;
  };
  for (const TableEntry& t : kScene15Table) {
    if (name == t.name) return by_path(t.category);
  }
  const std::string squashed = Squash(name);
  for (const auto& c : categories_) {
    if (Squash(StripPrefix(c.path)) == squashed) return &c;
  }
  for (const auto& c : categories_) {
    std::string_view rest = StripPrefix(c.path);
    if (Lower(rest.substr(0, rest.find('/'))) == name) return &c;
  }
  return nullptr;
}

int Places365Labels::Tag(ReferenceSet& set) const {
  int matched = 0;
  for (ReferenceEnvironment& e : set.environments) {
    const Places365Category* c = Match(e.name);
    if (c == nullptr) continue;
    ++matched;
    e.kind = c->kind;
    if (e.phrase.empty() || e.phrase == DefaultPhrase(e.name)) e.phrase = PhraseFor(e.name, *c);
    if (std::find(e.aliases.begin(), e.aliases.end(), c->path) == e.aliases.end()) {
      e.aliases.push_back(c->path);
    }
  }
  return matched;
}

}  // namespace kenning::references
