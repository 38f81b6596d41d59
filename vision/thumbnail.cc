#include "vision/thumbnail.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace kenning::vision {

StatusOr<std::string> EncodeThumbnail(const cv::Mat& bgr, int max_side) {
  if (bgr.empty()) return InvalidArgumentError("cannot make a thumbnail of an empty image");
  cv::Mat small = bgr;
  const int longer = std::max(bgr.cols, bgr.rows);
  if (longer > max_side) {
    const double f = static_cast<double>(max_side) / longer;
    cv::resize(bgr, small, cv::Size(), f, f, cv::INTER_AREA);
  }
  std::vector<uchar> jpeg;
  if (!cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, 80})) {
    return InternalError("JPEG encoding of the thumbnail failed");
  }
  return std::string(jpeg.begin(), jpeg.end());
}

}  // namespace kenning::vision
