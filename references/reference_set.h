#ifndef KENNING_REFERENCES_REFERENCE_SET_H_
#define KENNING_REFERENCES_REFERENCE_SET_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "base/status_or.h"
#include "search/types.h"

namespace kenning::references {

//! Indoor/outdoor tag of an environment (Places365 IO labels: 1 indoor, 2 outdoor).
enum class SceneKind { kUnknown = 0, kIndoor = 1, kOutdoor = 2 };

//! "unknown", "indoor", "outdoor".
std::string_view SceneKindName(SceneKind kind);

//! One reference environment (a stand-in for an MIT Places category).
struct ReferenceEnvironment {
  std::string name;                  //!< folder / label name, e.g. "livingroom"
  std::string phrase;                //!< words for the semantic space, e.g. "living room"
  std::vector<std::string> aliases;  //!< other names, e.g. the Places365 "/l/living_room"
  SceneKind kind = SceneKind::kUnknown;
  search::Matrix embeddings;             //!< one row per image (images × dim)
  std::vector<std::string> image_paths;  //!< row order; empty for imported vectors
};

//! A labelled set of visual embeddings with the embedder that produced them.
//! Plain data; thread-compatible.
struct ReferenceSet {
  std::string embedder_name;
  std::string embedder_version;  //!< VisualEmbedder::version(); compare before mixing vectors
  std::string dataset;           //!< e.g. "scene15/train"
  int dim = 0;
  std::vector<ReferenceEnvironment> environments;

  int64_t image_count() const;
  //! Every image's embedding, environments in order (image_count() × dim).
  search::Matrix Stacked() const;
  //! For each row of Stacked(), the index of its environment.
  std::vector<int> RowEnvironments() const;
  //! The environment with this name or alias, or nullptr.
  const ReferenceEnvironment* Find(std::string_view name) const;
  //! Consistency: dim > 0, every matrix has dim columns, finite values,
  //! unique non-empty names, image_paths empty or one per row. DataLoss or
  //! InvalidArgument with what is wrong.
  Status Validate() const;
};

//! Writes the set to `path` atomically (a temporary file renamed over it).
//! Format (little-endian): "KNREFS" 0x00 0x01, uint64 header length, a JSON
//! header (embedder, dataset, dim, environments with names, tags, row counts
//! and image paths), float32 rows of all environments in order, and the
//! SHA-256 of every preceding byte.
Status SaveReferenceSet(const ReferenceSet& set, const std::filesystem::path& path);

//! Reads a file written by SaveReferenceSet. NotFound when missing, DataLoss
//! when truncated, corrupt (checksum mismatch) or not a reference file.
StatusOr<ReferenceSet> LoadReferenceSet(const std::filesystem::path& path);

}  // namespace kenning::references

#endif  // KENNING_REFERENCES_REFERENCE_SET_H_
