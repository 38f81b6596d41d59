// DecodeImage on uploaded frame bytes, with a pixel limit as the server sets
// it (ApiLimits::max_image_pixels; small here so decoding stays cheap). An
// image the decoder returns must be 8-bit BGR or 8-bit one channel
// (greyscale) and within the limit, which the limit check makes before
// decoding from the header PeekImageSize reads.

#include <cstddef>
#include <cstdint>
#include <span>

#include <opencv2/core.hpp>

#include "tests/fuzz/fuzz_check.h"
#include "vision/image_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kenning;
  kenning::vision::ImageDecodeOptions options;
  options.max_pixels = 1 << 16;
  const std::span<const uint8_t> bytes(data, size);
  auto image = kenning::vision::DecodeImage(bytes, options);
  if (!image.ok()) {
    const StatusCode code = image.status().code();
    fuzz::Require(code == StatusCode::kInvalidArgument || code == StatusCode::kResourceExhausted,
                  "a refused image is InvalidArgument or ResourceExhausted");
    return 0;
  }
  fuzz::Require(image->type() == CV_8UC3 || image->type() == CV_8UC1,
                "a decoded image is 8-bit BGR or 8-bit greyscale");
  const uint64_t pixels = static_cast<uint64_t>(image->cols) * static_cast<uint64_t>(image->rows);
  fuzz::Require(pixels > 0 && pixels <= options.max_pixels, "a decoded image is within the limit");
  fuzz::Require(kenning::vision::PeekImageSize(bytes).has_value(),
                "a decoded image has a readable header");
  fuzz::Require(kenning::vision::AsBgr8(*image).ok(),
                "a decoded image is accepted by the embedders");
  return 0;
}
