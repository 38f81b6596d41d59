#ifndef KENNING_VISION_VISUAL_EMBEDDER_H_
#define KENNING_VISION_VISUAL_EMBEDDER_H_

#include <span>
#include <string>

#include <opencv2/core.hpp>

#include "base/status_or.h"
#include "search/types.h"

namespace kenning::vision {

//! Maps an image to a fixed-length embedding (the visual space of the paper).
//! Implementations: OnnxEmbedder (a CNN such as MobileNetV2) and GistEmbedder
//! (a built-in scene descriptor). Every implementation's Embed/EmbedBatch are
//! thread-safe on one shared instance (see each class for how).
class VisualEmbedder {
 public:
  virtual ~VisualEmbedder() = default;

  //! Short stable name used on the CLI and in configs ("mobilenetv2", "gist").
  virtual std::string name() const = 0;
  //! Length of every embedding this embedder returns.
  virtual int dim() const = 0;
  //! Identifies exactly what produced a vector (model hash, preprocessing,
  //! parameters). Goes into every answer and every reference file; vectors
  //! from different versions must not be compared.
  virtual std::string version() const = 0;

  //! Embeds one 8-bit image: BGR (CV_8UC3) preferred, greyscale (CV_8UC1) and
  //! BGRA accepted. Any size; each embedder documents its resize policy.
  //! InvalidArgument for an empty or non-8-bit image.
  virtual StatusOr<search::Vector> Embed(const cv::Mat& bgr) const = 0;

  //! Embeds several images: row i of the result (images.size() × dim()) is
  //! Embed(images[i]). The first failure is returned with the image index.
  virtual StatusOr<search::Matrix> EmbedBatch(std::span<const cv::Mat> images) const;
};

}  // namespace kenning::vision

#endif  // KENNING_VISION_VISUAL_EMBEDDER_H_
