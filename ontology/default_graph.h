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

//! The default graph: "indoor", "outdoor", "outdoor natural" (aliases
//! "nature", "natural") is_a outdoor, "outdoor man-made" (aliases "man-made",
//! "urban") is_a outdoor; with a Places365 folder also every category, is_a
//! indoor or outdoor by its IO label.
StatusOr<std::vector<ConceptDraft>> DefaultConcepts(
    const std::optional<std::filesystem::path>& places365, std::vector<NamedRelation>* relations);

//! Adds the default graph to the store (idempotent: what exists is kept).
StatusOr<MergeResult> SeedDefaultGraph(Store& store,
                                       const std::optional<std::filesystem::path>& places365,
                                       const Actor& actor);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_DEFAULT_GRAPH_H_
