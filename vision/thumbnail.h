#ifndef KENNING_VISION_THUMBNAIL_H_
#define KENNING_VISION_THUMBNAIL_H_

#include <string>

#include <opencv2/core.hpp>

#include "base/status_or.h"

namespace kenning::vision {

//! A JPEG (quality 80) of `bgr` scaled down so its longer side is at most
//! `max_side` pixels (never up), for prompts and timelines. Thread-safe.
StatusOr<std::string> EncodeThumbnail(const cv::Mat& bgr, int max_side = 320);

}  // namespace kenning::vision

#endif  // KENNING_VISION_THUMBNAIL_H_
