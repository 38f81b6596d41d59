#include "ontology/default_graph.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "base/paths.h"
#include "ontology/sqlite_store.h"
#include "tests/ontology/temp_dir.h"

namespace kenning::ontology {
namespace {

const std::vector<std::string> kScene15 = {"bedroom",    "coast",      "forest",      "highway",
                                           "industrial", "insidecity", "kitchen",     "livingroom",
                                           "mountain",   "office",     "opencountry", "store",
                                           "street",     "suburb",     "tallbuilding"};

DefaultGraphSources Scene15Only() { return {std::nullopt, kScene15}; }

// The scene15 environments a concept covers in the store's graph.
std::set<std::string> Under(const KnowledgeGraph& graph, const std::string& concept_name) {
  std::set<std::string> out;
  const Concept* c = graph.Resolve(concept_name);
  EXPECT_NE(c, nullptr) << concept_name;
  if (c == nullptr) return out;
  for (const std::string& env : kScene15) {
    auto path = graph.BestPath(graph.Find(env)->id, c->id);
    if (path && path->weight > 0) out.insert(env);
  }
  return out;
}

TEST(DefaultGraphTest, PlacesEveryReferenceEnvironmentUnderBroadConcepts) {
  TempDir dir;
  auto store = OpenStore(dir.path());
  auto seeded = SeedDefaultGraphOnce(*store, Scene15Only());
  ASSERT_TRUE(seeded.ok()) << seeded.status().ToString();
  ASSERT_TRUE(seeded->has_value());
  auto graph = store->LoadGraph();
  ASSERT_TRUE(graph.ok());
  // DESIGN.md's natural classes, and the indoor ones of scene15.
  EXPECT_EQ(Under(*graph, "nature"),
            (std::set<std::string>{"coast", "forest", "mountain", "opencountry"}));
  const std::set<std::string> indoor = {"bedroom", "kitchen", "livingroom", "office", "store"};
  EXPECT_EQ(Under(*graph, "indoors"), indoor);
  std::set<std::string> outdoor(kScene15.begin(), kScene15.end());
  for (const std::string& e : indoor) outdoor.erase(e);
  EXPECT_EQ(Under(*graph, "outdoors"), outdoor);
  EXPECT_EQ(Under(*graph, "water"), (std::set<std::string>{"coast"}));
  EXPECT_EQ(Under(*graph, "home"), (std::set<std::string>{"bedroom", "kitchen", "livingroom"}));
  EXPECT_EQ(Under(*graph, "traffic"), (std::set<std::string>{"highway", "street"}));
  EXPECT_EQ(Under(*graph, "buildings"), (std::set<std::string>{"insidecity", "tallbuilding"}));
  EXPECT_EQ(Under(*graph, "workplaces"), (std::set<std::string>{"industrial", "office", "store"}));
  // The names experts write for the environments.
  for (const auto& [written, environment] :
       std::vector<std::pair<std::string, std::string>>{{"living room", "livingroom"},
                                                        {"beaches", "coast"},
                                                        {"downtown", "insidecity"},
                                                        {"skyscrapers", "tallbuilding"}}) {
    const Concept* c = graph->Resolve(written);
    ASSERT_NE(c, nullptr) << written;
    EXPECT_EQ(c->name, environment) << written;
  }
  // All of it kenning's.
  for (const Relation& r : graph->relations()) EXPECT_EQ(r.author, "kenning");
  for (const Concept& c : graph->concepts()) EXPECT_EQ(c.created_by, "kenning");
}

TEST(DefaultGraphTest, SeedsOnceAndKeepsWhatExpertsDeleted) {
  TempDir dir;
  auto store = OpenStore(dir.path());
  ASSERT_TRUE(SeedDefaultGraphOnce(*store, Scene15Only()).ok());
  auto graph = store->LoadGraph();
  ASSERT_TRUE(graph.ok());
  const int64_t forest = graph->Find("forest")->id, nature = graph->Find("nature")->id;
  int64_t edge = 0;
  for (const Relation& r : graph->relations()) {
    if (r.from == forest && r.to == nature) edge = r.id;
  }
  ASSERT_NE(edge, 0);
  ASSERT_TRUE(store->DeleteRelation(edge, kAlice).ok());
  // A restart: seeded before, so nothing comes back.
  auto again = SeedDefaultGraphOnce(*store, Scene15Only());
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->has_value());
  auto after = store->LoadGraph();
  ASSERT_TRUE(after.ok());
  for (const Relation& r : after->relations()) EXPECT_NE(r.id, edge);
  EXPECT_EQ(after->relations().size(), graph->relations().size() - 1);
  // Exported like any edit, with its author.
  auto k = store->ExportKnowledge();
  ASSERT_TRUE(k.ok());
  EXPECT_EQ(k->relations.size(), after->relations().size());
  int seed_rows = 0;
  ASSERT_TRUE(store
                  ->QueryAudit({.action = kSeedAction},
                               [&](const AuditRecord& row) {
                                 ++seed_rows;
                                 EXPECT_EQ(row.actor, "kenning");
                                 return true;
                               })
                  .ok());
  EXPECT_EQ(seed_rows, 1);
}

TEST(DefaultGraphTest, LeavesAGraphSomeoneShapedAlone) {
  TempDir dir;
  auto store = OpenStore(dir.path());
  ASSERT_TRUE(store->CreateConcept({"nature", "", {}, ConceptKind::kEnvironment}, kAlice).ok());
  auto seeded = SeedDefaultGraphOnce(*store, Scene15Only());
  ASSERT_TRUE(seeded.ok());
  EXPECT_FALSE(seeded->has_value());
  auto graph = store->LoadGraph();
  ASSERT_TRUE(graph.ok());
  EXPECT_EQ(graph->concepts().size(), 1u);
  EXPECT_TRUE(graph->relations().empty());
}

TEST(DefaultGraphTest, AnExplicitSeedKeepsWhatExpertsSaid) {
  TempDir dir;
  auto store = OpenStore(dir.path());
  // An expert's "woods" (another concept than forest) and "nature is_a forest".
  auto woods = store->CreateConcept({"woods", "", {}, ConceptKind::kEnvironment}, kAlice);
  auto nature = store->CreateConcept({"nature", "", {}, ConceptKind::kEnvironment}, kAlice);
  auto forest = store->CreateConcept({"forest", "", {}, ConceptKind::kReference}, kAlice);
  ASSERT_TRUE(woods.ok() && nature.ok() && forest.ok());
  // nature is_a forest: the seed's forest is_a nature would close a cycle.
  ASSERT_TRUE(store->AddRelation({nature->id, forest->id, RelationType::kIsA, {}}, kAlice).ok());
  auto merged = SeedDefaultGraph(*store, Scene15Only(), SeedActor());
  ASSERT_TRUE(merged.ok()) << merged.status().ToString();
  // forest's alias "woods"; forest is_a nature and forest is_a vegetation
  // (vegetation is_a nature is_a forest): both would close a cycle.
  EXPECT_EQ(merged->left_out, 3);
  auto graph = store->LoadGraph();
  ASSERT_TRUE(graph.ok());
  EXPECT_EQ(graph->Find("woods")->id, woods->id);
  EXPECT_EQ(graph->Find("woodland")->id, forest->id);  // its other alias was free
  EXPECT_FALSE(graph->BestPath(forest->id, nature->id).has_value());
  EXPECT_TRUE(graph->BestPath(graph->Find("mountain")->id, nature->id).has_value());
}

TEST(DefaultGraphTest, ReadsPlaces365AndSunAttributes) {
  auto places = FindSharedData("places365");
  if (!places) GTEST_SKIP() << "places365/ not found under " << SharedDataPath();
  // First lines of the files: /a/airfield 2 (outdoor), /a/airplane_cabin 1 (indoor).
  TempDir dir;
  auto store = OpenStore(dir.path());
  auto seeded = SeedDefaultGraphOnce(*store, {places, kScene15});
  ASSERT_TRUE(seeded.ok()) << seeded.status().ToString();
  auto graph = store->LoadGraph();
  ASSERT_TRUE(graph.ok());
  const int64_t indoor = graph->Find("indoor")->id, outdoor = graph->Find("outdoor")->id;
  EXPECT_TRUE(graph->BestPath(graph->Find("airfield")->id, outdoor).has_value());
  EXPECT_TRUE(graph->BestPath(graph->Find("airplane cabin")->id, indoor).has_value());
  EXPECT_EQ(graph->Find("basketball court (indoor)")->phrase, "basketball court indoor");
  // /b/beach is coast's alias, so it joins coast rather than being a concept.
  EXPECT_EQ(graph->Find("beach")->name, "coast");
  // labels_sunattribute.txt lists "still water" and "trees".
  EXPECT_EQ(graph->Find("still water")->name, "water");
  EXPECT_EQ(graph->Find("trees")->name, "vegetation");
  // Every category is a concept except those whose name another holds.
  std::ifstream categories(*places / "categories_places365.txt");
  int lines = 0;
  for (std::string line; std::getline(categories, line);) lines += !line.empty();
  EXPECT_EQ(lines, 365);
  EXPECT_GT(graph->concepts().size(), 365u);
  // Still nature is exactly the four natural scene15 classes.
  EXPECT_EQ(Under(*graph, "nature"),
            (std::set<std::string>{"coast", "forest", "mountain", "opencountry"}));
}

}  // namespace
}  // namespace kenning::ontology
