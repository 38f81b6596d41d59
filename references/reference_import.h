#ifndef KENNING_REFERENCES_REFERENCE_IMPORT_H_
#define KENNING_REFERENCES_REFERENCE_IMPORT_H_

#include <filesystem>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "references/reference_places365.h"
#include "references/reference_set.h"

namespace kenning::references {

//! Reads a CSV of numbers, one embedding per line, comma-separated. A first
//! line that does not parse as numbers is taken as a header and skipped.
//! InvalidArgument (with line and column) for a bad number or a ragged row.
StatusOr<search::Matrix> ReadCsvMatrix(const std::filesystem::path& path);

//! One label per line (trailing whitespace trimmed; empty lines are errors).
StatusOr<std::vector<std::string>> ReadLabels(const std::filesystem::path& path);

struct ReferenceImportOptions {
  std::string embedder_name;     //!< required: what produced the vectors
  std::string embedder_version;  //!< required
  std::string dataset;
  const Places365Labels* places = nullptr;
};

//! Builds a reference set from embeddings computed elsewhere: a .npy
//! (float32, 2-D) or .csv matrix and a labels file with one environment name
//! per row. Environments appear in order of first appearance. InvalidArgument
//! when the counts differ, the embedder is not named, or values are not finite.
StatusOr<ReferenceSet> ImportReferenceSet(const std::filesystem::path& embeddings,
                                          const std::filesystem::path& labels,
                                          const ReferenceImportOptions& options);

}  // namespace kenning::references

#endif  // KENNING_REFERENCES_REFERENCE_IMPORT_H_
