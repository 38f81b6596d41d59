#ifndef KENNING_VISION_IMAGE_DECODER_H_
#define KENNING_VISION_IMAGE_DECODER_H_

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include <opencv2/core.hpp>

#include "base/status_or.h"

namespace kenning::vision {

//! Limits applied while decoding untrusted image bytes (robot uploads).
struct ImageDecodeOptions {
  //! Largest accepted width × height; larger images fail with
  //! ResourceExhausted before any pixel is decoded (the size is read from the
  //! JPEG SOF / PNG IHDR header first). Default 40 megapixels.
  uint64_t max_pixels = 40'000'000;
};

//! Width and height from a JPEG (SOFn marker) or PNG (IHDR chunk) header
//! without decoding pixels; nullopt when the bytes are neither format or the
//! header is truncated.
std::optional<cv::Size> PeekImageSize(std::span<const uint8_t> bytes);

//! Decodes JPEG or PNG bytes into an 8-bit image: one channel for a
//! greyscale image (a one-component JPEG, a PNG of colour type 0), else
//! 3-channel BGR (cv::imdecode with IMREAD_GRAYSCALE or IMREAD_COLOR). Alpha
//! is dropped, 16-bit PNG is scaled to 8 bits, and the JPEG
//! EXIF orientation tag (values 1–8) is applied, so the result is upright as
//! a viewer would show it. Errors: InvalidArgument for empty, unrecognised or
//! corrupt bytes; ResourceExhausted past options.max_pixels. Thread-safe.
StatusOr<cv::Mat> DecodeImage(std::span<const uint8_t> bytes,
                              const ImageDecodeOptions& options = {});

//! Reads a file and decodes it as DecodeImage does; NotFound when the file
//! cannot be read. Error messages name the file.
StatusOr<cv::Mat> ReadImageFile(const std::filesystem::path& path,
                                const ImageDecodeOptions& options = {});

//! Whether a file name ends in .jpg, .jpeg or .png (any case): the images
//! kenning reads from folders.
bool IsImageFileName(const std::filesystem::path& path);

//! Returns `image` as 8-bit greyscale or BGR: CV_8UC1 and CV_8UC3 are
//! shared (no copy), CV_8UC4 loses alpha. Anything else (empty, float,
//! 16-bit) is InvalidArgument. For embedders that treat one channel as three
//! equal ones without expanding it.
StatusOr<cv::Mat> AsGreyOrBgr8(const cv::Mat& image);

//! AsGreyOrBgr8, then CV_8UC1 expanded to 3 equal channels: always 8-bit
//! 3-channel BGR. Used by embedders to accept decoded frames.
StatusOr<cv::Mat> AsBgr8(const cv::Mat& image);

}  // namespace kenning::vision

#endif  // KENNING_VISION_IMAGE_DECODER_H_
