#ifndef KENNING_REFERENCES_REFERENCE_PLACES365_H_
#define KENNING_REFERENCES_REFERENCE_PLACES365_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "base/status_or.h"
#include "references/reference_set.h"

namespace kenning::references {

//! One Places365 scene category.
struct Places365Category {
  std::string path;   //!< "/l/living_room", "/f/field/wild"
  std::string words;  //!< "living room", "field wild"
  SceneKind kind = SceneKind::kUnknown;
};

//! The Places365 category list with indoor/outdoor labels, used to tag
//! reference environments and give them natural-language phrases.
//!
//! How an environment name is matched (first rule that applies):
//!  1. A fixed table for the 15-Scene names that are not Places365 names:
//!     insidecity → /d/downtown, opencountry → /f/field/wild, suburb →
//!     /r/residential_neighborhood, tallbuilding → /s/skyscraper, industrial →
//!     /i/industrial_area, store → /g/general_store/indoor; these also set the
//!     phrase ("inside city", "open country", "suburb", "tall building",
//!     "industrial area", "store").
//!  2. Exact match after dropping the letter prefix, '_' and '/', case-
//!     insensitively: "livingroom" = "/l/living_room", "kitchen" =
//!     "/k/kitchen" (not "/r/restaurant_kitchen").
//!  3. The first category whose first segment equals the name:
//!     "forest" → "/f/forest/broadleaf".
//! Otherwise there is no match (kind unknown).
class Places365Labels {
 public:
  //! Reads categories_places365.txt ("/a/airfield 0" lines) and
  //! IO_places365.txt ("/a/airfield 2": 1 indoor, 2 outdoor).
  static StatusOr<Places365Labels> Load(const std::filesystem::path& categories,
                                        const std::filesystem::path& indoor_outdoor);
  //! Load() from <folder>/categories_places365.txt and <folder>/IO_places365.txt.
  static StatusOr<Places365Labels> LoadFolder(const std::filesystem::path& folder);

  const std::vector<Places365Category>& categories() const { return categories_; }

  //! The matching category, or nullptr.
  const Places365Category* Match(std::string_view environment_name) const;

  //! Sets kind, phrase (unless already set) and adds the category path as an
  //! alias for every environment that matches. Returns the number matched.
  int Tag(ReferenceSet& set) const;

 private:
  std::vector<Places365Category> categories_;
};

//! The default phrase for an environment name without a Places365 match:
//! '_' and '-' become spaces ("dining_room" → "dining room").
std::string DefaultPhrase(std::string_view name);

}  // namespace kenning::references

#endif  // KENNING_REFERENCES_REFERENCE_PLACES365_H_
