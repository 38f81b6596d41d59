#include "vision/camera_sweep.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace kenning::vision {

StatusOr<std::vector<cv::Mat>> SimulateCameraSweep(const cv::Mat& photo, uint64_t seed,
                                                   const CameraSweepOptions& options) {
  if (photo.empty() || photo.depth() != CV_8U) {
    return InvalidArgumentError("a camera sweep needs a decoded 8-bit photo");
  }
  if (options.frames < 1 || !(options.window > 0 && options.window <= 1) ||
      !(options.zoom > 0 && options.zoom <= 1) ||
      !(options.brightness >= 0 && options.brightness < 1)) {
    return InvalidArgumentError(
        "camera sweep: frames ≥ 1, window and zoom in (0, 1], brightness in [0, 1)");
  }
  // Positions are the window's top-left corner as a fraction of the room the
  // first window leaves, so every window lies inside the photo.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double x0 = unit(rng), y0 = unit(rng), x1 = unit(rng), y1 = unit(rng);
  const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
  const double w = photo.cols, h = photo.rows;
  std::vector<cv::Mat> out;
  out.reserve(static_cast<size_t>(options.frames));
  for (int f = 0; f < options.frames; ++f) {
    const double t = options.frames == 1 ? 0.0 : static_cast<double>(f) / (options.frames - 1);
    const double size = options.window * (1.0 - t * (1.0 - options.zoom));
    const int cw = std::max(1, static_cast<int>(std::lround(w * size)));
    const int ch = std::max(1, static_cast<int>(std::lround(h * size)));
    const double fx = x0 + t * (x1 - x0), fy = y0 + t * (y1 - y0);
    const int left = static_cast<int>(std::lround(fx * (photo.cols - cw)));
    const int top = static_cast<int>(std::lround(fy * (photo.rows - ch)));
    cv::Mat frame;
    photo(cv::Rect(left, top, cw, ch)).convertTo(frame, -1, 1.0 + sign * t * options.brightness);
    out.push_back(std::move(frame));
  }
  return out;
}

}  // namespace kenning::vision
