#ifndef KENNING_REFERENCES_REFERENCE_BUILDER_H_
#define KENNING_REFERENCES_REFERENCE_BUILDER_H_

#include <filesystem>
#include <string>

#include "base/status_or.h"
#include "references/reference_places365.h"
#include "references/reference_set.h"
#include "vision/image_decoder.h"
#include "vision/visual_embedder.h"

namespace kenning::references {

struct ReferenceBuildOptions {
  //! Worker threads (0 = all hardware threads). Each worker decodes and embeds
  //! whole images on the shared embedder (thread-safe: OnnxEmbedder hands each
  //! concurrent caller its own cv::dnn::Net).
  int threads = 0;
  //! Images per environment, 0 = all (first N in file-name order).
  int max_per_environment = 0;
  std::string dataset;   //!< recorded in the set; default: the folder name
  bool progress = true;  //!< a progress bar on stderr
  vision::ImageDecodeOptions decode;
  const Places365Labels* places = nullptr;  //!< tags environments when given
};

//! Embeds an image folder laid out as DIR/<environment>/*.{jpg,jpeg,png}
//! (e.g. scene15/train). Environments and images are taken in sorted name
//! order, so a build is deterministic. Image paths are stored relative to DIR.
//! NotFound for a missing folder, InvalidArgument when it has no environment
//! folders with images, and the first image error (with its path).
StatusOr<ReferenceSet> BuildReferenceSet(const std::filesystem::path& dir,
                                         const vision::VisualEmbedder& embedder,
                                         const ReferenceBuildOptions& options = {});

}  // namespace kenning::references

#endif  // KENNING_REFERENCES_REFERENCE_BUILDER_H_
