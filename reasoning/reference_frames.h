#ifndef KENNING_REASONING_REFERENCE_FRAMES_H_
#define KENNING_REASONING_REFERENCE_FRAMES_H_

#include <memory>
#include <vector>

#include "reasoning/visual_space.h"

namespace kenning::reasoning {

//! Every reference image seen as a frame of its environment, with what
//! CA-expert reads of a frame, each computed against the other reference
//! images only (leave-one-out, so an image does not find itself): the visual
//! relatedness v_e (the method's rule) and, when the method fits a share
//! width, the membership share. Exact distances (no sketch). Immutable.
struct ReferenceFrames {
  std::vector<int> environment;                  //!< N, the image's own environment
  std::vector<std::vector<double>> relatedness;  //!< N × E
  std::vector<std::vector<double>> membership;   //!< N × E, or empty
  std::vector<int64_t> images_per_environment;   //!< E

  //! Builds them for `visual` (N² distances: about a second for scene15).
  static ReferenceFrames Build(const VisualSpace& visual);
  //! The same, computed once per visual space and shared (thread-safe): the
  //! last space asked for is kept while its callers hold it.
  static std::shared_ptr<const ReferenceFrames> For(
      const std::shared_ptr<const VisualSpace>& visual);
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_REFERENCE_FRAMES_H_
