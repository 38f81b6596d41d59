#include "ontology/knowledge_graph.h"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <set>
#include <tuple>
#include <unordered_set>

namespace kenning::ontology {

StatusOr<KnowledgeGraph> KnowledgeGraph::Build(const std::vector<Concept>& concepts,
                                               const std::vector<Relation>& relations) {
  KnowledgeGraph graph;
  for (const Concept& c : concepts) KENNING_RETURN_IF_ERROR(graph.AddConcept(c));
  for (const Relation& r : relations) KENNING_RETURN_IF_ERROR(graph.AddRelation(r));
  return graph;
}

Status KnowledgeGraph::CheckConcept(const ConceptDraft& draft, int64_t replacing_id) const {
  if (NormalizeName(draft.name).empty()) {
    return InvalidArgumentError("a concept needs a name; give one such as 'forest'");
  }
  std::vector<std::string> keys = {NormalizeName(draft.name)};
  for (const std::string& alias : draft.aliases) {
    std::string key = NormalizeName(alias);
    if (key.empty()) return InvalidArgumentError("concept '" + draft.name + "' has an empty alias");
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) {
      return InvalidArgumentError("concept '" + draft.name + "' lists '" + alias +
                                  "' twice among its name and aliases");
    }
    keys.push_back(key);
  }
  for (const std::string& key : keys) {
    auto it = names_.find(key);
    if (it != names_.end() && it->second != replacing_id) {
      return ConflictError("the name '" + key + "' is already used by concept '" +
                           NameOf(it->second) + "' (id " + std::to_string(it->second) +
                           "); choose another name or edit that concept");
    }
  }
  return Status::Ok();
}

Status KnowledgeGraph::CheckRelation(const RelationDraft& draft) const {
  for (int64_t id : {draft.from, draft.to}) {
    if (Get(id) == nullptr) {
      return NotFoundError("no concept with id " + std::to_string(id) +
                           "; create the concept before relating it");
    }
  }
  if (draft.weight && !(*draft.weight >= 0.0 && *draft.weight <= 1.0)) {
    return InvalidArgumentError("relation weight must be in [0, 1]");
  }
  if (draft.from == draft.to) {
    return InvalidArgumentError("concept '" + NameOf(draft.from) + "' cannot be related to itself");
  }
  for (const Relation& r : relations_) {
    bool same = r.type == draft.type && r.from == draft.from && r.to == draft.to;
    bool mirrored = draft.type == RelationType::kRelatedTo && r.type == draft.type &&
                    r.from == draft.to && r.to == draft.from;
    if (same || mirrored) {
      return ConflictError("relation '" + NameOf(r.from) + " " +
                           std::string(RelationTypeName(r.type)) + " " + NameOf(r.to) +
                           "' already exists (id " + std::to_string(r.id) + ")");
    }
  }
  if (draft.type == RelationType::kIsA) {
    if (auto back = IsA(draft.to, draft.from)) {
      std::string cycle = NameOf(draft.from) + " is_a " + NameOf(draft.to);
      for (const Relation& r : *back) cycle += " is_a " + NameOf(r.to);
      return InvalidArgumentError("'" + NameOf(draft.from) + " is_a " + NameOf(draft.to) +
                                  "' would create the is_a cycle " + cycle +
                                  "; remove one of those relations first");
    }
  }
  return Status::Ok();
}

Status KnowledgeGraph::AddConcept(Concept concept_value) {
  // Ids start at 1: 0 is CheckConcept's "replacing no concept", and the store
  // gives a concept without an id (0) a new one, which its relations would
  // then miss.
  if (concept_value.id < 1) {
    return InvalidArgumentError("concept '" + concept_value.name + "' has id " +
                                std::to_string(concept_value.id) + "; concept ids start at 1");
  }
  if (Get(concept_value.id) != nullptr) {
    return ConflictError("concept id " + std::to_string(concept_value.id) + " already exists");
  }
  KENNING_RETURN_IF_ERROR(CheckConcept(
      {concept_value.name, concept_value.phrase, concept_value.aliases, concept_value.kind}));
  names_[NormalizeName(concept_value.name)] = concept_value.id;
  for (const std::string& alias : concept_value.aliases) {
    names_[NormalizeName(alias)] = concept_value.id;
  }
  concept_index_[concept_value.id] = concepts_.size();
  concepts_.push_back(std::move(concept_value));
  return Status::Ok();
}

Status KnowledgeGraph::AddRelation(Relation relation) {
  KENNING_RETURN_IF_ERROR(
      CheckRelation({relation.from, relation.to, relation.type, relation.weight}));
  relations_.push_back(std::move(relation));
  return Status::Ok();
}

Status KnowledgeGraph::RemoveRelation(int64_t id) {
  auto it = std::find_if(relations_.begin(), relations_.end(),
                         [id](const Relation& r) { return r.id == id; });
  if (it == relations_.end()) return NotFoundError("no relation with id " + std::to_string(id));
  relations_.erase(it);
  return Status::Ok();
}

const Concept* KnowledgeGraph::Get(int64_t id) const {
  auto it = concept_index_.find(id);
  return it == concept_index_.end() ? nullptr : &concepts_[it->second];
}

const Concept* KnowledgeGraph::Find(std::string_view name) const {
  auto it = names_.find(NormalizeName(name));
  return it == names_.end() ? nullptr : Get(it->second);
}

const Concept* KnowledgeGraph::Resolve(std::string_view text) const {
  std::string key = NormalizeName(text);
  if (const Concept* c = Find(key)) return c;
  for (std::string_view suffix : {" environments", " environment", " areas", " area", " scenes",
                                  " scene", " places", " place"}) {
    if (key.size() > suffix.size() && key.ends_with(suffix)) {
      key.resize(key.size() - suffix.size());
      if (const Concept* c = Find(key)) return c;
      break;
    }
  }
  if (key.size() > 3 && key.ends_with("ies")) {
    if (const Concept* c = Find(key.substr(0, key.size() - 3) + "y")) return c;
  }
  if (key.size() > 2 && key.ends_with('s')) {
    if (const Concept* c = Find(key.substr(0, key.size() - 1))) return c;
  }
  if (key.size() > 3 && key.ends_with("es")) {  // "beaches", "churches"
    if (const Concept* c = Find(key.substr(0, key.size() - 2))) return c;
  }
  return nullptr;
}

std::vector<Ancestor> KnowledgeGraph::Ancestors(int64_t id) const {
  std::vector<Ancestor> out;
  if (Get(id) == nullptr) return out;
  std::unordered_map<int64_t, std::vector<Relation>> paths = {{id, {}}};
  std::deque<int64_t> queue = {id};
  while (!queue.empty()) {
    int64_t current = queue.front();
    queue.pop_front();
    for (const Relation& r : relations_) {
      if (r.type != RelationType::kIsA || r.from != current || paths.count(r.to)) continue;
      std::vector<Relation> path = paths[current];
      path.push_back(r);
      paths[r.to] = path;
      out.push_back({r.to, std::move(path)});
      queue.push_back(r.to);
    }
  }
  return out;
}

std::optional<std::vector<Relation>> KnowledgeGraph::IsA(int64_t a, int64_t b) const {
  if (a == b && Get(a) != nullptr) return std::vector<Relation>{};
  for (Ancestor& ancestor : Ancestors(a)) {
    if (ancestor.concept_id == b) return std::move(ancestor.path);
  }
  return std::nullopt;
}

std::vector<Relation> KnowledgeGraph::RelatedTo(int64_t id) const {
  std::vector<Relation> out;
  for (const Relation& r : relations_) {
    if (r.type == RelationType::kRelatedTo && (r.from == id || r.to == id)) out.push_back(r);
  }
  return out;
}

double EdgeWeight(const Relation& r) {
  if (r.weight) return *r.weight;
  return r.type == RelationType::kIsA ? 1.0 : kRelatedToWeight;
}

std::optional<WeightedPath> KnowledgeGraph::BestPath(int64_t from, int64_t to) const {
  if (Get(from) == nullptr || Get(to) == nullptr) return std::nullopt;
  if (from == to) return WeightedPath{1.0, {}};
  // The edges leaving each concept as they may be walked.
  std::unordered_map<int64_t, std::vector<Relation>> out;
  for (const Relation& r : relations_) {
    if (EdgeWeight(r) <= 0) continue;
    out[r.from].push_back(r);
    if (r.type == RelationType::kRelatedTo) {
      Relation back = r;
      std::swap(back.from, back.to);
      out[r.to].push_back(back);
    }
  }
  // Dijkstra on the product of weights (all in (0, 1]): the heaviest label
  // settles first and can only get lighter by going on.
  std::unordered_map<int64_t, WeightedPath> best = {{from, {1.0, {}}}};
  using Key = std::tuple<double, size_t, int64_t>;  // (-weight, edges, concept)
  std::set<Key> frontier = {{-1.0, 0, from}};
  std::unordered_set<int64_t> settled;
  while (!frontier.empty()) {
    const int64_t current = std::get<2>(*frontier.begin());
    frontier.erase(frontier.begin());
    if (!settled.insert(current).second) continue;
    if (current == to) return best[current];
    const WeightedPath here = best[current];
    for (const Relation& r : out[current]) {
      if (settled.count(r.to)) continue;
      const double w = here.weight * EdgeWeight(r);
      auto it = best.find(r.to);
      const bool better = it == best.end() || w > it->second.weight ||
                          (w == it->second.weight && here.path.size() + 1 < it->second.path.size());
      if (!better) continue;
      if (it != best.end()) frontier.erase({-it->second.weight, it->second.path.size(), r.to});
      WeightedPath next{w, here.path};
      next.path.push_back(r);
      frontier.insert({-w, next.path.size(), r.to});
      best[r.to] = std::move(next);
    }
  }
  return std::nullopt;
}

std::string KnowledgeGraph::DescribePath(const std::vector<Relation>& path) const {
  if (path.empty()) return "";
  std::string out = NameOf(path.front().from);
  for (const Relation& r : path) {
    out += " " + std::string(RelationTypeName(r.type)) + " " + NameOf(r.to) + " (" + r.author;
    if (const double w = EdgeWeight(r); w != 1.0) {
      char text[32];
      std::snprintf(text, sizeof(text), ", %.3g", w);
      out += text;
    }
    out += ")";
  }
  return out;
}

std::string KnowledgeGraph::NameOf(int64_t id) const {
  const Concept* c = Get(id);
  return c == nullptr ? "#" + std::to_string(id) : c->name;
}

}  // namespace kenning::ontology
