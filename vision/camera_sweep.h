#ifndef KENNING_VISION_CAMERA_SWEEP_H_
#define KENNING_VISION_CAMERA_SWEEP_H_

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status_or.h"

namespace kenning::vision {

//! A slowly moving camera over one still photo: a window of `window` × the
//! photo's width and height pans in a straight line between two random
//! positions, shrinks to `zoom` × its size (a slow zoom in), and the
//! brightness drifts linearly to 1 ± `brightness`; frames are evenly spaced
//! along that path (e.g. 30 frames: 3 s at 10 frames/s).
struct CameraSweepOptions {
  int frames = 30;
  double window = 0.8;       //!< of the photo's width and height, in (0, 1]
  double zoom = 0.9;         //!< the last window's size relative to the first, in (0, 1]
  double brightness = 0.05;  //!< the largest brightness change, in [0, 1)
};

//! The frames (8-bit, the photo's type, window-sized crops) of a sweep over
//! `photo`. Deterministic: the same photo, seed and options give the same
//! frames. InvalidArgument for an empty photo or options out of range.
StatusOr<std::vector<cv::Mat>> SimulateCameraSweep(const cv::Mat& photo, uint64_t seed,
                                                   const CameraSweepOptions& options = {});

}  // namespace kenning::vision

#endif  // KENNING_VISION_CAMERA_SWEEP_H_
