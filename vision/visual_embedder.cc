#include "vision/visual_embedder.h"

namespace kenning::vision {

StatusOr<search::Matrix> VisualEmbedder::EmbedBatch(std::span<const cv::Mat> images) const {
  search::Matrix out(static_cast<Eigen::Index>(images.size()), dim());
  for (size_t i = 0; i < images.size(); ++i) {
    StatusOr<search::Vector> v = Embed(images[i]);
    if (!v.ok()) return v.status().WithContext("image " + std::to_string(i));
    out.row(static_cast<Eigen::Index>(i)) = v->transpose();
  }
  return out;
}

}  // namespace kenning::vision
