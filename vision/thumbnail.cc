#include "vision/thumbnail.h"

#include <algorithm>
#include <span>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/image_decoder.h"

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

std::shared_ptr<const LazyThumbnail> LazyThumbnail::Of(std::string_view encoded,
                                                       const cv::Mat& decoded) {
  std::shared_ptr<LazyThumbnail> t(new LazyThumbnail());
  if (encoded.size() > kKeepBytes) {
    StatusOr<std::string> jpeg = EncodeThumbnail(decoded);
    t->jpeg_ = jpeg.ok() ? *std::move(jpeg) : std::string();
  } else {
    t->source_ = std::string(encoded);
    t->pixels_ = static_cast<uint64_t>(decoded.total());
  }
  return t;
}

std::string LazyThumbnail::Jpeg() const {
  std::lock_guard<std::mutex> lock(mu_);
  if (!jpeg_) {
    ImageDecodeOptions options;
    options.max_pixels = std::max<uint64_t>(pixels_, 1);
    StatusOr<cv::Mat> image = DecodeImage(
        std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(source_.data()), source_.size()),
        options);
    StatusOr<std::string> jpeg =
        image.ok() ? EncodeThumbnail(*image) : StatusOr<std::string>(image.status());
    jpeg_ = jpeg.ok() ? *std::move(jpeg) : std::string();
    source_ = std::string();
  }
  return *jpeg_;
}

}  // namespace kenning::vision
