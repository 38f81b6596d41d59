#ifndef KENNING_VISION_THUMBNAIL_H_
#define KENNING_VISION_THUMBNAIL_H_

#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "base/status_or.h"

namespace kenning::vision {

//! A JPEG (quality 80) of `bgr` scaled down so its longer side is at most
//! `max_side` pixels (never up), for prompts and timelines. Thread-safe.
StatusOr<std::string> EncodeThumbnail(const cv::Mat& bgr, int max_side = 320);

//! A frame's thumbnail (EncodeThumbnail's), made the first time it is asked
//! for: most frames never need one (a prompt keeps its frame's, the robots
//! view shows each robot's latest), and encoding one costs about as much as
//! decoding the image. Until then it holds the image as it came; an image of
//! more than `kKeepBytes` is made into its thumbnail at once instead, so a
//! kept frame never holds more than that. Thread-safe.
class LazyThumbnail {
 public:
  static constexpr size_t kKeepBytes = 256 * 1024;

  //! The thumbnail of `decoded`, which was decoded from `encoded`.
  static std::shared_ptr<const LazyThumbnail> Of(std::string_view encoded, const cv::Mat& decoded);

  //! The JPEG, made on the first call; "" when it cannot be made.
  std::string Jpeg() const;

 private:
  LazyThumbnail() = default;

  mutable std::mutex mu_;
  mutable std::string source_;  // the image as it came, until the JPEG is made
  mutable std::optional<std::string> jpeg_;
  uint64_t pixels_ = 0;  // the decoded image's, so decoding it again passes the same limit
};

}  // namespace kenning::vision

#endif  // KENNING_VISION_THUMBNAIL_H_
