#include "vision/gist_embedder.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "vision/image_decoder.h"
#include "vision/image_resize.h"

namespace kenning::vision {
namespace {

constexpr int kN = GistEmbedder::kImageSize + 2 * GistEmbedder::kPadding;  // 192
constexpr double kPi = std::numbers::pi;

// Signed frequency (cycles per image) of DFT index k in an unshifted spectrum.
double Frequency(int k) { return k < kN / 2 ? k : k - kN; }

// A real transfer function as a 2-channel (re, im) matrix with equal
// channels, so that spectrum.mul() scales both parts.
cv::Mat AsComplex(const cv::Mat& transfer) {
  cv::Mat t2;
  cv::merge(std::vector<cv::Mat>{transfer, transfer}, t2);
  return t2;
}

}  // namespace

GistEmbedder::GistEmbedder() {
  // Low-pass for whitening and contrast normalisation: exp(-(fx²+fy²)/s1²),
  // s1 = fc / sqrt(ln 2), so the gain is 0.5 at fc = 4 cycles per image.
  const double s1 = 4.0 / std::sqrt(std::log(2.0));
  cv::Mat lowpass(kN, kN, CV_32F);
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) {
      double fx = Frequency(x), fy = Frequency(y);
      lowpass.at<float>(y, x) = static_cast<float>(std::exp(-(fx * fx + fy * fy) / (s1 * s1)));
    }
  }
  lowpass_ = AsComplex(lowpass);
  // Gabor bank: G = exp(-3.5 (|f|/f0 - 1)² - 2π θ²), |f| in cycles/pixel,
  // f0 = 0.3 / 1.85^s, θ the angle to the filter's orientation j·π/8
  // (wrapped to [-π, π]); the radial and angular widths follow Oliva &
  // Torralba's filter bank (bandwidth constant 0.35·10, angular constant 1).
  cv::Mat radius(kN, kN, CV_64F), angle(kN, kN, CV_64F);  // cycles/pixel, radians
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) {
      double fx = Frequency(x), fy = Frequency(y);
      radius.at<double>(y, x) = std::sqrt(fx * fx + fy * fy) / kN;
      angle.at<double>(y, x) = std::atan2(fy, fx);
    }
  }
  for (int s = 0; s < kScales; ++s) {
    const double f0 = 0.3 / std::pow(1.85, s);
    for (int j = 0; j < kOrientations; ++j) {
      const double phase = kPi / kOrientations * j;
      cv::Mat g(kN, kN, CV_32F);
      for (int i = 0; i < kN * kN; ++i) {
        double theta = angle.at<double>(i) + phase;
        if (theta > kPi) theta -= 2 * kPi;
        double radial = radius.at<double>(i) / f0 - 1;
        g.at<float>(i) =
            static_cast<float>(std::exp(-3.5 * radial * radial - 2 * kPi * theta * theta));
      }
      filters_.push_back(AsComplex(g));
    }
  }
}

std::string GistEmbedder::version() const {
  return "gist/v1:128px,pad32,fc4,4x8gabor,4x4grid,lab4x4w0.5";
}

cv::Mat GistEmbedder::Prefilter(const cv::Mat& img) const {
  cv::Mat spectrum, low, high, energy, local;
  cv::dft(img, spectrum, cv::DFT_COMPLEX_OUTPUT);
  cv::dft(spectrum.mul(lowpass_), low, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  high = img - low;
  cv::dft(high.mul(high), spectrum, cv::DFT_COMPLEX_OUTPUT);
  cv::dft(spectrum.mul(lowpass_), local, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  cv::sqrt(cv::abs(local), local);
  return high / (0.2 + local);
}

StatusOr<search::Vector> GistEmbedder::Embed(const cv::Mat& image) const {
  KENNING_ASSIGN_OR_RETURN(cv::Mat bgr, AsBgr8(image));
  cv::Mat square = ResizeAndCenterCrop(bgr, cv::Size(kImageSize, kImageSize));

  cv::Mat grey, log_grey, padded;
  cv::cvtColor(square, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(log_grey, CV_32F);
  cv::log(log_grey + 1.0f, log_grey);
  cv::copyMakeBorder(log_grey, padded, kPadding, kPadding, kPadding, kPadding, cv::BORDER_REFLECT);
  cv::Mat spectrum;
  cv::dft(Prefilter(padded), spectrum, cv::DFT_COMPLEX_OUTPUT);

  search::Vector out(dim());
  const cv::Rect centre(kPadding, kPadding, kImageSize, kImageSize);
  // Buffers are reused across the 32 filters: each is ~300 KB, and fresh
  // allocations of that size cost a page-fault storm per filter.
  cv::Mat product, response, parts[2], magnitude, pooled;
  for (int f = 0; f < static_cast<int>(filters_.size()); ++f) {
    cv::multiply(spectrum, filters_[f], product);
    cv::dft(product, response, cv::DFT_INVERSE | cv::DFT_SCALE);
    cv::split(response(centre), parts);
    cv::magnitude(parts[0], parts[1], magnitude);
    // INTER_AREA to 4 × 4 is the exact mean of each 32 × 32 cell.
    cv::resize(magnitude, pooled, cv::Size(kGrid, kGrid), 0, 0, cv::INTER_AREA);
    for (int cell = 0; cell < kGrid * kGrid; ++cell) {
      out[f * kGrid * kGrid + cell] = pooled.at<float>(cell / kGrid, cell % kGrid);
    }
  }

  cv::Mat unit, lab, cells;
  square.convertTo(unit, CV_32FC3, 1.0 / 255.0);
  cv::cvtColor(unit, lab, cv::COLOR_BGR2Lab);  // L 0..100, a and b about -127..127
  cv::resize(lab, cells, cv::Size(kGrid, kGrid), 0, 0, cv::INTER_AREA);
  for (int cell = 0; cell < kGrid * kGrid; ++cell) {
    const cv::Vec3f& v = cells.at<cv::Vec3f>(cell / kGrid, cell % kGrid);
    for (int c = 0; c < 3; ++c) out[kGistDim + cell * 3 + c] = kColourWeight * v[c] / 100.0f;
  }
  return out;
}

}  // namespace kenning::vision
