#include "vision/image_decoder.h"

#include <gtest/gtest.h>

#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace kenning::vision {
namespace {

// A 40×20 (wide) image: left half red, right half blue (BGR order).
cv::Mat TwoColourImage() {
  cv::Mat img(20, 40, CV_8UC3, cv::Scalar(0, 0, 255));
  img(cv::Rect(20, 0, 20, 20)).setTo(cv::Scalar(255, 0, 0));
  return img;
}

std::vector<uint8_t> Encode(const cv::Mat& img, const std::string& ext) {
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, img, bytes));
  return bytes;
}

// Inserts an APP1 Exif segment holding one IFD0 entry, Orientation (0x0112,
// SHORT) = `orientation`, right after the JPEG SOI marker. Big-endian TIFF.
std::vector<uint8_t> WithExifOrientation(const std::vector<uint8_t>& jpeg, uint16_t orientation) {
  std::vector<uint8_t> tiff = {'M',
                               'M',
                               0x00,
                               0x2A,
                               0x00,
                               0x00,
                               0x00,
                               0x08,  // header, IFD at 8
                               0x00,
                               0x01,  // 1 entry
                               0x01,
                               0x12,
                               0x00,
                               0x03,
                               0x00,
                               0x00,
                               0x00,
                               0x01,  // tag, SHORT, 1
                               static_cast<uint8_t>(orientation >> 8),
                               static_cast<uint8_t>(orientation & 0xFF),
                               0x00,
                               0x00,
                               0x00,
                               0x00,
                               0x00,
                               0x00};  // no next IFD
  std::vector<uint8_t> payload = {'E', 'x', 'i', 'f', 0x00, 0x00};
  payload.insert(payload.end(), tiff.begin(), tiff.end());
  uint16_t length = static_cast<uint16_t>(payload.size() + 2);
  std::vector<uint8_t> out = {jpeg[0],
                              jpeg[1],
                              0xFF,
                              0xE1,
                              static_cast<uint8_t>(length >> 8),
                              static_cast<uint8_t>(length & 0xFF)};
  out.insert(out.end(), payload.begin(), payload.end());
  out.insert(out.end(), jpeg.begin() + 2, jpeg.end());
  return out;
}

bool IsRed(const cv::Vec3b& p) { return p[2] > 200 && p[0] < 60; }
bool IsBlue(const cv::Vec3b& p) { return p[0] > 200 && p[2] < 60; }

TEST(ImageDecoderTest, EmptyBytesAreInvalidArgument) {
  StatusOr<cv::Mat> r = DecodeImage({});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

TEST(ImageDecoderTest, GarbageBytesAreInvalidArgument) {
  std::vector<uint8_t> garbage(1000, 0x5A);
  EXPECT_EQ(DecodeImage(garbage).status().code(), StatusCode::kInvalidArgument);
}

TEST(ImageDecoderTest, TruncatedJpegIsInvalidArgument) {
  std::vector<uint8_t> jpeg = Encode(TwoColourImage(), ".jpg");
  jpeg.resize(jpeg.size() / 4);  // the header survives, the scan data does not
  StatusOr<cv::Mat> r = DecodeImage(jpeg);
  // libjpeg may fill a truncated scan with grey; it must not succeed with a
  // full-size red/blue image, and if it fails the code is InvalidArgument.
  if (!r.ok()) {
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  } else {
    EXPECT_FALSE(IsBlue(r->at<cv::Vec3b>(15, 35)));
  }
}

TEST(ImageDecoderTest, GreyscalePngStaysOneChannel) {
  cv::Mat grey(8, 12, CV_8UC1, cv::Scalar(77));
  StatusOr<cv::Mat> r = DecodeImage(Encode(grey, ".png"));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->type(), CV_8UC1);
  EXPECT_EQ(r->size(), cv::Size(12, 8));
  EXPECT_EQ(r->at<uint8_t>(3, 4), 77);
}

// A 16-bit greyscale PNG is scaled to 8 bits in its one channel, as the colour
// decoding scales each of its three.
TEST(ImageDecoderTest, DeepGreyscalePngStaysOneChannelScaledToEightBits) {
  cv::Mat deep(6, 10, CV_16UC1);
  for (int y = 0; y < deep.rows; ++y)
    for (int x = 0; x < deep.cols; ++x)
      deep.at<uint16_t>(y, x) = static_cast<uint16_t>(1000 * (x + y));
  const std::vector<uint8_t> bytes = Encode(deep, ".png");
  StatusOr<cv::Mat> r = DecodeImage(bytes);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->type(), CV_8UC1);
  // 16 bits to 8 keeps the high byte: 1000 × 7 = 7000 is 0x1B58, so 0x1B = 27.
  EXPECT_EQ(r->at<uint8_t>(3, 4), 27);
  cv::Mat colour = cv::imdecode(bytes, cv::IMREAD_COLOR);
  EXPECT_EQ(colour.at<cv::Vec3b>(3, 4), cv::Vec3b(27, 27, 27));
}

// A one-component JPEG decodes to its one channel, holding the values that
// a colour decoding repeats in each of its three channels.
TEST(ImageDecoderTest, GreyscaleJpegStaysOneChannelWithTheColourDecodingsValues) {
  cv::Mat grey(24, 40, CV_8UC1);
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) grey.at<uint8_t>(y, x) = static_cast<uint8_t>(6 * x + y);
  const std::vector<uint8_t> bytes = Encode(grey, ".jpg");
  StatusOr<cv::Mat> r = DecodeImage(bytes);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->type(), CV_8UC1);
  ASSERT_EQ(r->size(), cv::Size(40, 24));
  cv::Mat colour = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_EQ(colour.type(), CV_8UC3);
  for (int y = 0; y < grey.rows; ++y) {
    for (int x = 0; x < grey.cols; ++x) {
      const cv::Vec3b c = colour.at<cv::Vec3b>(y, x);
      ASSERT_EQ(c, cv::Vec3b(r->at<uint8_t>(y, x), r->at<uint8_t>(y, x), r->at<uint8_t>(y, x)))
          << "at " << x << ", " << y;
    }
  }
  // A colour JPEG stays three channels.
  StatusOr<cv::Mat> bgr = DecodeImage(Encode(TwoColourImage(), ".jpg"));
  ASSERT_TRUE(bgr.ok()) << bgr.status().ToString();
  EXPECT_EQ(bgr->type(), CV_8UC3);
}

TEST(ImageDecoderTest, PeeksJpegAndPngSizes) {
  EXPECT_EQ(PeekImageSize(Encode(TwoColourImage(), ".jpg")), cv::Size(40, 20));
  EXPECT_EQ(PeekImageSize(Encode(TwoColourImage(), ".png")), cv::Size(40, 20));
  std::vector<uint8_t> garbage(64, 0x00);
  EXPECT_EQ(PeekImageSize(garbage), std::nullopt);
}

TEST(ImageDecoderTest, TooManyPixelsIsResourceExhausted) {
  ImageDecodeOptions options;
  options.max_pixels = 40 * 20 - 1;
  StatusOr<cv::Mat> r = DecodeImage(Encode(TwoColourImage(), ".png"), options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
  options.max_pixels = 40 * 20;
  EXPECT_TRUE(DecodeImage(Encode(TwoColourImage(), ".png"), options).ok());
}

TEST(ImageDecoderTest, JpegWithoutExifKeepsLayout) {
  StatusOr<cv::Mat> r = DecodeImage(Encode(TwoColourImage(), ".jpg"));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size(), cv::Size(40, 20));
  EXPECT_TRUE(IsRed(r->at<cv::Vec3b>(10, 5)));
  EXPECT_TRUE(IsBlue(r->at<cv::Vec3b>(10, 35)));
}

// EXIF orientation 6 means "rotate 90° clockwise to display": the 40×20
// image becomes 20 wide × 40 high, the left (red) half ends up on top.
TEST(ImageDecoderTest, AppliesExifOrientationRotate90) {
  StatusOr<cv::Mat> r = DecodeImage(WithExifOrientation(Encode(TwoColourImage(), ".jpg"), 6));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), cv::Size(20, 40));
  EXPECT_TRUE(IsRed(r->at<cv::Vec3b>(5, 10)));
  EXPECT_TRUE(IsBlue(r->at<cv::Vec3b>(35, 10)));
}

// Orientation 3 is a 180° rotation: same size, red now on the right.
TEST(ImageDecoderTest, AppliesExifOrientationRotate180) {
  StatusOr<cv::Mat> r = DecodeImage(WithExifOrientation(Encode(TwoColourImage(), ".jpg"), 3));
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), cv::Size(40, 20));
  EXPECT_TRUE(IsBlue(r->at<cv::Vec3b>(10, 5)));
  EXPECT_TRUE(IsRed(r->at<cv::Vec3b>(10, 35)));
}

TEST(ImageDecoderTest, MissingFileIsNotFound) {
  EXPECT_EQ(ReadImageFile("/nonexistent/kenning.jpg").status().code(), StatusCode::kNotFound);
}

TEST(ImageDecoderTest, AsBgr8ExpandsGreyAndRejectsFloat) {
  cv::Mat grey(2, 2, CV_8UC1, cv::Scalar(9));
  StatusOr<cv::Mat> bgr = AsBgr8(grey);
  ASSERT_TRUE(bgr.ok());
  EXPECT_EQ(bgr->type(), CV_8UC3);
  EXPECT_EQ(AsBgr8(cv::Mat(2, 2, CV_32FC3)).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(AsBgr8(cv::Mat()).status().code(), StatusCode::kInvalidArgument);
}

TEST(ImageDecoderTest, AsGreyOrBgr8KeepsOneChannelAndDropsAlpha) {
  cv::Mat grey(2, 3, CV_8UC1, cv::Scalar(9));
  StatusOr<cv::Mat> kept = AsGreyOrBgr8(grey);
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->type(), CV_8UC1);
  EXPECT_EQ(kept->data, grey.data);  // shared, not copied
  StatusOr<cv::Mat> bgr = AsGreyOrBgr8(cv::Mat(2, 3, CV_8UC4, cv::Scalar(1, 2, 3, 200)));
  ASSERT_TRUE(bgr.ok());
  EXPECT_EQ(bgr->type(), CV_8UC3);
  EXPECT_EQ(bgr->at<cv::Vec3b>(1, 2), cv::Vec3b(1, 2, 3));
  EXPECT_EQ(AsGreyOrBgr8(cv::Mat(2, 2, CV_16UC1)).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(AsGreyOrBgr8(cv::Mat()).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace kenning::vision
