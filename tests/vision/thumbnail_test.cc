#include "vision/thumbnail.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/image_decoder.h"

namespace kenning::vision {
namespace {

// A 640 × 480 picture with structure in it (a gradient and a square), so its
// JPEG is not trivially small.
cv::Mat Picture(int width, int height) {
  cv::Mat img(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x % 256), static_cast<uchar>(y % 256),
                                          static_cast<uchar>((x + y) % 256));
    }
  }
  cv::rectangle(img, cv::Rect(width / 4, height / 4, width / 2, height / 2), cv::Scalar(0, 0, 255),
                -1);
  return img;
}

std::string Encoded(const cv::Mat& img, const std::string& ext) {
  std::vector<uchar> bytes;
  EXPECT_TRUE(cv::imencode(ext, img, bytes));
  return std::string(bytes.begin(), bytes.end());
}

cv::Size SizeOf(const std::string& jpeg) {
  StatusOr<cv::Mat> image = DecodeImage(
      std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(jpeg.data()), jpeg.size()));
  EXPECT_TRUE(image.ok()) << image.status().ToString();
  return image.ok() ? image->size() : cv::Size();
}

// The longer side becomes 320 (640 × 480 → 320 × 240; 240 × 640 → 120 × 320);
// a smaller image keeps its size.
TEST(ThumbnailTest, TheLongerSideIsAtMost320) {
  EXPECT_EQ(SizeOf(*EncodeThumbnail(Picture(640, 480))), cv::Size(320, 240));
  EXPECT_EQ(SizeOf(*EncodeThumbnail(Picture(240, 640))), cv::Size(120, 320));
  EXPECT_EQ(SizeOf(*EncodeThumbnail(Picture(200, 100))), cv::Size(200, 100));
}

// Made later from the image as it came, the thumbnail is the one made at
// once from its decoded pixels, byte for byte, and the same on every call.
TEST(ThumbnailTest, ALazyThumbnailIsTheThumbnailOfTheImage) {
  const std::string png = Encoded(Picture(640, 480), ".png");
  ASSERT_LT(png.size(), LazyThumbnail::kKeepBytes);
  const cv::Mat decoded = *DecodeImage(
      std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(png.data()), png.size()));
  const std::string expected = *EncodeThumbnail(decoded);
  auto lazy = LazyThumbnail::Of(png, decoded);
  EXPECT_EQ(lazy->Jpeg(), expected);
  EXPECT_EQ(lazy->Jpeg(), expected);
}

// A small image is kept as it came and only made into a JPEG when asked:
// bytes that do not decode then give no thumbnail. A large one is made at
// once from the decoded pixels (so the bytes are not kept, and what they
// are no longer matters).
TEST(ThumbnailTest, OnlyImagesOverTheKeepLimitAreMadeAtOnce) {
  const cv::Mat pixels = Picture(64, 48);
  EXPECT_EQ(LazyThumbnail::Of("not an image", pixels)->Jpeg(), "");
  const std::string large(LazyThumbnail::kKeepBytes + 1, 'x');
  const std::string made = LazyThumbnail::Of(large, pixels)->Jpeg();
  EXPECT_EQ(made, *EncodeThumbnail(pixels));
  EXPECT_EQ(SizeOf(made), cv::Size(64, 48));
}

}  // namespace
}  // namespace kenning::vision
