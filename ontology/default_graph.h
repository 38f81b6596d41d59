#ifndef KENNING_ONTOLOGY_DEFAULT_GRAPH_H_
#define KENNING_ONTOLOGY_DEFAULT_GRAPH_H_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "ontology/store.h"

namespace kenning::ontology {

//! One Places365 scene category, e.g. label "/b/basketball_court/indoor".
struct Places365Category {
  std::string label;    //!< as in the file
  int index = 0;        //!< the class index (second column of categories_places365.txt)
  std::string name;     //!< "basketball court (indoor)"
  std::string phrase;   //!< "basketball court indoor"
  bool indoor = false;  //!< IO_places365.txt: 1 indoor, 2 outdoor
};

//! Reads categories_places365.txt ("/a/airfield 0") and IO_places365.txt
//! ("/a/airfield 2") from `folder`. DataLoss for a malformed line or a
//! category missing from the IO file.
StatusOr<std::vector<Places365Category>> ReadPlaces365(const std::filesystem::path& folder);

//! Reads labels_sunattribute.txt (one SUN scene attribute a line, "still
//! water") from `folder`; NotFound when the file is absent.
StatusOr<std::vector<std::string>> ReadSunAttributes(const std::filesystem::path& folder);

//! What the default graph is built from; every part is optional.
struct DefaultGraphSources {
  //! A folder with categories_places365.txt and IO_places365.txt (and
  //! optionally labels_sunattribute.txt), read in place.
  std::optional<std::filesystem::path> places365;
  //! The reference environments' names ("forest", "livingroom"): each is
  //! placed under the broad concepts that cover it.
  std::vector<std::string> environments;
};

//! The default knowledge graph as concepts and named relations:
//! - broad concepts with aliases: indoor, outdoor, nature, man-made, urban,
//!   water, vegetation, home, room, workplace, traffic, building;
//! - aliases of the scene15 environments ("living room", "downtown", "beach");
//! - each environment given in `sources` is_a the broad concepts that cover
//!   it (scene15 names by a built-in table; any name matching a Places365
//!   category by its indoor/outdoor label);
//! - with Places365, every category as a concept, is_a indoor or outdoor,
//!   and the SUN attributes that name a broad concept as its aliases.
//! Without any file it is the built-in part alone. DataLoss for a malformed
//! Places365 file.
struct DefaultGraph {
  std::vector<ConceptDraft> concepts;
  std::vector<NamedRelation> relations;
};
StatusOr<DefaultGraph> BuildDefaultGraph(const DefaultGraphSources& sources);

//! Merges the default graph into the store (MergeGraph: what exists is kept,
//! aliases taken and edges that would close a cycle are left out).
StatusOr<MergeResult> SeedDefaultGraph(Store& store, const DefaultGraphSources& sources,
                                       const Actor& actor);

//! The author of the seeded graph, and the audit action that marks a store
//! as seeded.
Actor SeedActor();  //!< {"kenning", "admin"}
inline constexpr const char* kSeedAction = "knowledge.seed";

//! Seeds the default graph once per store: when no audit row kSeedAction
//! exists, merges it as SeedActor() and appends that row (with the counts
//! and sources). Returns what was added, or nullopt when the store was
//! seeded before (what experts deleted since is therefore not seeded again)
//! or when its graph already holds relations or concepts other than the
//! reference environments (someone else's graph; the row records that it
//! was left alone, and `kenning knowledge seed` still merges on demand).
StatusOr<std::optional<MergeResult>> SeedDefaultGraphOnce(Store& store,
                                                          const DefaultGraphSources& sources);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_DEFAULT_GRAPH_H_
