#ifndef KENNING_VISION_IMAGE_RESIZE_H_
#define KENNING_VISION_IMAGE_RESIZE_H_

#include <opencv2/core.hpp>

namespace kenning::vision {

//! The embedders' resize policy: scales `image` (keeping its aspect ratio) so
//! that it just covers `size` — the shorter side matches — then crops the
//! centre `size`. Area averaging when shrinking, bilinear when enlarging.
//! Returns a new continuous image of the same type.
cv::Mat ResizeAndCenterCrop(const cv::Mat& image, cv::Size size);

}  // namespace kenning::vision

#endif  // KENNING_VISION_IMAGE_RESIZE_H_
