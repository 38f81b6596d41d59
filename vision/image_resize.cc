#include "vision/image_resize.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace kenning::vision {

cv::Mat ResizeAndCenterCrop(const cv::Mat& image, cv::Size size) {
  double factor = std::max(static_cast<double>(size.width) / image.cols,
                           static_cast<double>(size.height) / image.rows);
  int w = std::max(size.width, static_cast<int>(std::lround(image.cols * factor)));
  int h = std::max(size.height, static_cast<int>(std::lround(image.rows * factor)));
  cv::Mat resized;
  cv::resize(image, resized, cv::Size(w, h), 0, 0, factor < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  return resized(cv::Rect((w - size.width) / 2, (h - size.height) / 2, size.width, size.height))
      .clone();
}

}  // namespace kenning::vision
