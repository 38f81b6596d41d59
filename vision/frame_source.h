#ifndef KENNING_VISION_FRAME_SOURCE_H_
#define KENNING_VISION_FRAME_SOURCE_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "base/status_or.h"

namespace kenning::vision {

//! One frame of a recording, as a robot would send it.
struct RecordedFrame {
  int64_t index = 0;   //!< 0-based among the frames taken
  int64_t source = 0;  //!< 0-based frame of the video, or position in the folder
  double time_s = 0;   //!< the frame's time in the recording
  std::string name;    //!< the image's file name, or "<video>#<source>"
  std::string image;   //!< JPEG or PNG bytes (a video frame is encoded as JPEG)
};

//! The frames of a recording taken at `fps` frames per second: a video file
//! (OpenCV videoio: whatever its FFmpeg or built-in MJPEG backend reads) from
//! which the first frame at or after each 1/fps step is taken, or a folder of
//! JPEG/PNG images in file-name order, one every 1/fps seconds.
class FrameSource {
 public:
  virtual ~FrameSource() = default;

  //! NotFound for a missing input, InvalidArgument for an fps outside
  //! (0, 1000], a folder without images, or a file no backend can open as a
  //! video (the message names it and the formats that work).
  static StatusOr<std::unique_ptr<FrameSource>> Open(const std::filesystem::path& input,
                                                     double fps);

  //! The next frame, nullopt after the last. DataLoss for a folder image
  //! that cannot be read.
  virtual StatusOr<std::optional<RecordedFrame>> Next() = 0;
};

}  // namespace kenning::vision

#endif  // KENNING_VISION_FRAME_SOURCE_H_
