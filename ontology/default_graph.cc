#include "ontology/default_graph.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <unordered_map>

#include "ontology/json_mapping.h"

namespace kenning::ontology {
namespace {

// A broad concept: what experts write about ("nature"), with the SUN
// attributes that name it too when labels_sunattribute.txt lists them.
struct Broad {
  const char* name;
  const char* phrase;
  std::vector<const char*> aliases;
  std::vector<const char*> sun_aliases;
  std::vector<const char*> parents;
};

const std::vector<Broad>& BroadConcepts() {
  static const std::vector<Broad> kBroad = {
      {"indoor", "indoor", {"indoors", "inside", "interior"}, {}, {}},
      {"outdoor", "outdoor", {"outdoors", "outside"}, {}, {}},
      {"nature", "nature", {"natural", "outdoor natural", "wilderness"}, {}, {"outdoor"}},
      {"man-made",
       "man-made",
       {"outdoor man-made", "artificial", "built environment"},
       {},
       {"outdoor"}},
      {"urban", "city", {"city", "town", "urban area"}, {}, {"man-made"}},
      {"water",
       "water",
       {"waterside", "waterfront", "sea"},
       {"running water", "still water", "surf"},
       {}},
      {"vegetation",
       "vegetation",
       {"greenery", "plants"},
       {"trees", "foliage", "shrubbery", "leaves", "grass"},
       {"nature"}},
      {"home", "home", {"household", "domestic", "residence", "apartment"}, {}, {"indoor"}},
      {"room", "room", {"indoor room"}, {}, {"indoor"}},
      {"workplace", "workplace", {"work", "place of work", "work place", "workspace"}, {}, {}},
      {"traffic", "traffic", {"road", "transport", "transportation", "vehicles"}, {}, {"man-made"}},
      {"building", "building", {"architecture", "high-rise"}, {}, {"man-made"}},
  };
  return kBroad;
}

// The scene15 environments: the broad concepts that cover each, and other
// names experts use for it.
struct Placement {
  const char* environment;
  std::vector<const char*> parents;
  std::vector<const char*> aliases;
};

const std::vector<Placement>& Scene15Placements() {
  static const std::vector<Placement> kPlacements = {
      {"bedroom", {"home", "room"}, {}},
      {"coast", {"nature", "water"}, {"beach", "shore", "seaside", "seashore"}},
      {"forest", {"nature", "vegetation"}, {"woods", "woodland"}},
      {"highway", {"man-made", "traffic"}, {"motorway", "freeway"}},
      {"industrial", {"man-made", "workplace"}, {"industrial area", "factory", "industry"}},
      {"insidecity",
       {"urban", "building"},
       {"inside city", "downtown", "city centre", "city center"}},
      {"kitchen", {"home", "room"}, {}},
      {"livingroom", {"home", "room"}, {"living room", "lounge", "sitting room"}},
      {"mountain", {"nature"}, {"mountainside"}},
      {"office", {"room", "workplace"}, {}},
      {"opencountry", {"nature", "vegetation"}, {"open country", "countryside", "field"}},
      {"store", {"indoor", "workplace"}, {"shop", "general store"}},
      {"street", {"urban", "traffic"}, {}},
      {"suburb", {"urban"}, {"residential area", "neighbourhood", "neighborhood"}},
      {"tallbuilding", {"urban", "building"}, {"tall building", "skyscraper"}},
  };
  return kPlacements;
}

// Lower-case letters and digits only: "living_room" and "livingroom" match.
std::string Squashed(std::string_view text) {
  std::string out;
  for (char c : NormalizeName(text)) {
    if (std::isalnum(static_cast<unsigned char>(c))) out += c;
  }
  return out;
}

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

std::vector<std::string> Strings(const std::vector<const char*>& in) {
  return {in.begin(), in.end()};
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

StatusOr<std::vector<std::string>> ReadSunAttributes(const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / "labels_sunattribute.txt";
  std::ifstream in(path);
  if (!in) return NotFoundError("cannot open '" + path.string() + "'");
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    std::string name = NormalizeName(line);
    if (!name.empty()) out.push_back(std::move(name));
  }
  return out;
}

StatusOr<DefaultGraph> BuildDefaultGraph(const DefaultGraphSources& sources) {
  std::vector<Places365Category> places;
  std::set<std::string> attributes;
  if (sources.places365) {
    KENNING_ASSIGN_OR_RETURN(places, ReadPlaces365(*sources.places365));
    auto sun = ReadSunAttributes(*sources.places365);
    if (sun.ok()) attributes.insert(sun->begin(), sun->end());
  }
  DefaultGraph g;
  std::set<std::string> broad_names;  // names and aliases of the broad concepts
  for (const Broad& b : BroadConcepts()) {
    ConceptDraft c{b.name, b.phrase, Strings(b.aliases), ConceptKind::kEnvironment};
    for (const char* a : b.sun_aliases) {
      if (attributes.count(a)) c.aliases.push_back(a);
    }
    broad_names.insert(NormalizeName(c.name));
    for (const std::string& a : c.aliases) broad_names.insert(NormalizeName(a));
    g.concepts.push_back(std::move(c));
    for (const char* parent : b.parents) g.relations.push_back({b.name, parent});
  }
  std::unordered_map<std::string, const Places365Category*> place_by_key;
  for (const Places365Category& c : places) place_by_key.emplace(Squashed(c.phrase), &c);
  for (const std::string& env : sources.environments) {
    const Placement* placed = nullptr;
    for (const Placement& p : Scene15Placements()) {
      if (Squashed(p.environment) == Squashed(env)) placed = &p;
    }
    // The environment's own concept exists once its reference set is saved;
    // listing it here adds it otherwise, and merges its aliases either way.
    ConceptDraft own{env, "", {}, ConceptKind::kReference};
    if (placed != nullptr) {
      own.aliases = Strings(placed->aliases);
      for (const char* parent : placed->parents) g.relations.push_back({env, parent});
    }
    g.concepts.push_back(std::move(own));
    if (auto it = place_by_key.find(Squashed(env)); placed == nullptr && it != place_by_key.end()) {
      g.relations.push_back({env, it->second->indoor ? "indoor" : "outdoor"});
    }
  }
  for (const Places365Category& c : places) {
    // "house" or "ocean" as a Places365 category is a scene of one kind, not
    // the broad concept of the same name.
    if (broad_names.count(NormalizeName(c.name))) continue;
    g.concepts.push_back({c.name, c.phrase, {}, ConceptKind::kEnvironment});
    g.relations.push_back({c.name, c.indoor ? "indoor" : "outdoor"});
  }
  return g;
}

StatusOr<MergeResult> SeedDefaultGraph(Store& store, const DefaultGraphSources& sources,
                                       const Actor& actor) {
  KENNING_ASSIGN_OR_RETURN(DefaultGraph g, BuildDefaultGraph(sources));
  return store.MergeGraph(g.concepts, g.relations, actor);
}

Actor SeedActor() { return {"kenning", "admin"}; }

StatusOr<std::optional<MergeResult>> SeedDefaultGraphOnce(Store& store,
                                                          const DefaultGraphSources& sources) {
  AuditFilter seeded;
  seeded.action = kSeedAction;
  seeded.limit = 1;
  bool found = false;
  KENNING_RETURN_IF_ERROR(store.QueryAudit(seeded, [&](const AuditRecord&) {
    found = true;
    return false;
  }));
  if (found) return std::optional<MergeResult>();
  AuditEntry entry;
  entry.actor = SeedActor().name;
  entry.role = SeedActor().role;
  entry.action = kSeedAction;
  entry.entity = "knowledge";
  // A graph someone has begun to shape (or imported) is theirs: adding
  // kenning's edges would change what their statements mean. Decided once.
  KENNING_ASSIGN_OR_RETURN(KnowledgeGraph graph, store.LoadGraph());
  const bool shaped =
      !graph.relations().empty() ||
      std::any_of(graph.concepts().begin(), graph.concepts().end(),
                  [](const Concept& c) { return c.kind != ConceptKind::kReference; });
  if (shaped) {
    entry.details_json =
        DumpJson({{"seeded", false}, {"reason", "the store already holds concepts or relations"}});
    KENNING_RETURN_IF_ERROR(store.AppendAudit(entry).status());
    return std::optional<MergeResult>();
  }
  KENNING_ASSIGN_OR_RETURN(MergeResult added, SeedDefaultGraph(store, sources, SeedActor()));
  entry.details_json =
      DumpJson({{"seeded", true},
                {"concepts_added", added.concepts_added},
                {"relations_added", added.relations_added},
                {"aliases_added", added.aliases_added},
                {"left_out", added.left_out},
                {"environments", sources.environments},
                {"places365", sources.places365 ? sources.places365->string() : ""}});
  KENNING_RETURN_IF_ERROR(store.AppendAudit(entry).status());
  return std::optional<MergeResult>(added);
}

}  // namespace kenning::ontology
