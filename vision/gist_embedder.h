#ifndef KENNING_VISION_GIST_EMBEDDER_H_
#define KENNING_VISION_GIST_EMBEDDER_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/visual_embedder.h"

namespace kenning::vision {

//! A built-in global scene descriptor that needs no model file: a GIST-like
//! "spatial envelope" (after Oliva & Torralba, 2001) plus coarse colour.
//!
//! Pipeline for one image:
//!  1. The shorter side is resized to 128 px (area averaging when shrinking),
//!     then the centre 128 × 128 is cropped (the same policy as OnnxEmbedder).
//!  2. Grey level g in 0..255 becomes log(1 + g), padded by 32 px (mirror) to
//!     192 × 192, whitened (minus its low-pass, Gaussian fc = 4 cycles/image)
//!     and divided by 0.2 + the local standard deviation (same low-pass).
//!  3. A bank of 32 Gabor filters, 4 scales (centre frequencies 0.3/1.85^s
//!     cycles/pixel, s = 0..3) × 8 orientations (j·π/8), is applied in the
//!     frequency domain (cv::dft); the response magnitude on the central
//!     128 × 128 is averaged on a 4 × 4 grid of 32 × 32 cells → 512 values.
//!  4. Colour: the mean CIE Lab (L/100, a/100, b/100) of each 4 × 4 cell,
//!     times kColourWeight → 48 values.
//!
//! Layout (dim 560): [(s * 8 + j) * 16 + cell] for s < 4, j < 8, cell = row*4
//! + column < 16, then 512 + cell * 3 + {L, a, b}. Greyscale images have a = b
//! = 0. Deterministic; Embed is thread-safe (the filters are built once in the
//! constructor and only read afterwards).
class GistEmbedder final : public VisualEmbedder {
 public:
  static constexpr int kImageSize = 128;
  static constexpr int kPadding = 32;
  static constexpr int kScales = 4;
  static constexpr int kOrientations = 8;
  static constexpr int kGrid = 4;
  static constexpr int kGistDim = kScales * kOrientations * kGrid * kGrid;  // 512
  static constexpr int kColourDim = kGrid * kGrid * 3;                      // 48
  //! Scales the colour block so that it informs without dominating the 512
  //! texture values: on scene15 both blocks have per-image L2 norms of about
  //! 1–1.5. Chosen by leave-one-out 1-NN on scene15 train (weights 0, 0.125,
  //! 0.25, 0.5, 1: 54.6%, 54.8%, 56.0%, 56.0%, 52.0%), never on test images.
  static constexpr float kColourWeight = 0.5f;

  GistEmbedder();

  std::string name() const override { return "gist"; }
  int dim() const override { return kGistDim + kColourDim; }
  std::string version() const override;
  StatusOr<search::Vector> Embed(const cv::Mat& bgr) const override;

 private:
  cv::Mat Prefilter(const cv::Mat& log_grey_padded) const;

  // Real transfer functions stored as N × N 2-channel matrices (N = 192).
  cv::Mat lowpass_;
  std::vector<cv::Mat> filters_;  //!< 32 Gabor filters, index s * 8 + j
};

}  // namespace kenning::vision

#endif  // KENNING_VISION_GIST_EMBEDDER_H_
