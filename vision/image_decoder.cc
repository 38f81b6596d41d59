#include "vision/image_decoder.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace kenning::vision {
namespace {

uint32_t BigEndian(std::span<const uint8_t> b, size_t at, int bytes) {
  uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | b[at + i];
  return v;
}

//! What a header says before any pixel is decoded.
struct Header {
  cv::Size size;
  bool grey = false;  //!< one channel: a one-component JPEG, a PNG of colour type 0
};

std::optional<Header> PeekPng(std::span<const uint8_t> b) {
  // 8-byte signature, then the IHDR chunk: length(4) "IHDR" width(4) height(4)
  // bit depth(1) colour type(1).
  static constexpr uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() < 24 || !std::equal(kSignature, kSignature + 8, b.begin())) return std::nullopt;
  if (b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') return std::nullopt;
  return Header{
      cv::Size(static_cast<int>(BigEndian(b, 16, 4)), static_cast<int>(BigEndian(b, 20, 4))),
      b.size() > 25 && b[25] == 0};
}

std::optional<Header> PeekJpeg(std::span<const uint8_t> b) {
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return std::nullopt;
  size_t at = 2;
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return std::nullopt;
    uint8_t marker = b[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {
      at += 2;  // markers without a length
      continue;
    }
    uint32_t length = BigEndian(b, at + 2, 2);
    bool is_sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (is_sof) {
      // length(2) precision(1) height(2) width(2) components(1)
      if (at + 9 > b.size()) return std::nullopt;
      return Header{cv::Size(static_cast<int>(BigEndian(b, at + 7, 2)),
                             static_cast<int>(BigEndian(b, at + 5, 2))),
                    at + 9 < b.size() && b[at + 9] == 1};
    }
    if (marker == 0xD9 || marker == 0xDA || length < 2) return std::nullopt;
    at += 2 + length;
  }
  return std::nullopt;
}

std::optional<Header> PeekHeader(std::span<const uint8_t> bytes) {
  if (auto png = PeekPng(bytes)) return png;
  return PeekJpeg(bytes);
}

}  // namespace

std::optional<cv::Size> PeekImageSize(std::span<const uint8_t> bytes) {
  std::optional<Header> header = PeekHeader(bytes);
  if (!header) return std::nullopt;
  return header->size;
}

StatusOr<cv::Mat> DecodeImage(std::span<const uint8_t> bytes, const ImageDecodeOptions& options) {
  if (bytes.empty()) {
    return InvalidArgumentError("image is empty (0 bytes); send JPEG or PNG bytes");
  }
  std::optional<Header> header = PeekHeader(bytes);
  if (!header) {
    return InvalidArgumentError("image is not a JPEG or PNG (unrecognised header in " +
                                std::to_string(bytes.size()) + " bytes)");
  }
  const cv::Size& size = header->size;
  uint64_t pixels = static_cast<uint64_t>(size.width) * static_cast<uint64_t>(size.height);
  if (pixels > options.max_pixels) {
    return ResourceExhaustedError("image is " + std::to_string(size.width) + "x" +
                                  std::to_string(size.height) + " = " + std::to_string(pixels) +
                                  " pixels, above the limit of " +
                                  std::to_string(options.max_pixels) + "; send a smaller image");
  }
  cv::Mat decoded;
  try {
    // cv::imdecode only reads the buffer; the Mat header does not copy it.
    cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<uint8_t*>(bytes.data()));
    // A greyscale image is decoded as its one channel: the same values
    // IMREAD_COLOR would repeat three times, without the expansion's work.
    decoded = cv::imdecode(buffer, header->grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return InvalidArgumentError(std::string("image could not be decoded: ") + e.what());
  }
  if (decoded.empty()) {
    return InvalidArgumentError("image could not be decoded (corrupt or truncated " +
                                std::to_string(bytes.size()) + "-byte JPEG/PNG)");
  }
  return decoded;
}

StatusOr<cv::Mat> ReadImageFile(const std::filesystem::path& path,
                                const ImageDecodeOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFoundError("cannot open image file " + path.string());
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  StatusOr<cv::Mat> image = DecodeImage(bytes, options);
  if (!image.ok()) return image.status().WithContext(path.string());
  return image;
}

StatusOr<cv::Mat> AsGreyOrBgr8(const cv::Mat& image) {
  if (image.empty()) return InvalidArgumentError("image is empty (0×0); pass a decoded image");
  if (image.depth() != CV_8U) {
    return InvalidArgumentError("image must have 8-bit channels (got OpenCV depth " +
                                std::to_string(image.depth()) + ")");
  }
  cv::Mat out;
  switch (image.channels()) {
    case 1:
    case 3: return image;
    case 4: cv::cvtColor(image, out, cv::COLOR_BGRA2BGR); return out;
    default:
      return InvalidArgumentError("image must have 1, 3 or 4 channels (got " +
                                  std::to_string(image.channels()) + ")");
  }
}

StatusOr<cv::Mat> AsBgr8(const cv::Mat& image) {
  KENNING_ASSIGN_OR_RETURN(cv::Mat pixels, AsGreyOrBgr8(image));
  if (pixels.channels() == 3) return pixels;
  cv::Mat out;
  cv::cvtColor(pixels, out, cv::COLOR_GRAY2BGR);
  return out;
}

bool IsImageFileName(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

}  // namespace kenning::vision
