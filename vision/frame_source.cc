#include "vision/frame_source.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "vision/image_decoder.h"

namespace kenning::vision {
namespace {

// JPEG quality of video frames sent on: what a robot's camera pipeline
// typically sends, and well above where MobileNetV2's embedding moves.
constexpr int kJpegQuality = 90;

class FolderSource final : public FrameSource {
 public:
  FolderSource(std::vector<std::filesystem::path> files, double fps)
      : files_(std::move(files)), fps_(fps) {}

  StatusOr<std::optional<RecordedFrame>> Next() override {
    if (next_ >= files_.size()) return std::optional<RecordedFrame>();
    const std::filesystem::path& file = files_[next_];
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) return DataLossError("cannot read " + file.string());
    RecordedFrame f;
    f.index = f.source = static_cast<int64_t>(next_);
    f.time_s = static_cast<double>(next_) / fps_;
    f.name = file.filename().string();
    f.image = std::move(bytes);
    ++next_;
    return std::optional<RecordedFrame>(std::move(f));
  }

 private:
  std::vector<std::filesystem::path> files_;
  double fps_;
  size_t next_ = 0;
};

class VideoSource final : public FrameSource {
 public:
  VideoSource(cv::VideoCapture capture, std::string name, double fps)
      : capture_(std::move(capture)), name_(std::move(name)), step_(1.0 / fps) {
    video_fps_ = capture_.get(cv::CAP_PROP_FPS);
  }

  StatusOr<std::optional<RecordedFrame>> Next() override {
    cv::Mat frame;
    while (capture_.read(frame)) {
      const int64_t source = read_++;
      // The frame's time from its number and the stream's rate (a container's
      // timestamps are not always there); 25 frames/s when the rate is unknown.
      const double rate = video_fps_ > 0 && std::isfinite(video_fps_) ? video_fps_ : 25.0;
      const double t = static_cast<double>(source) / rate;
      if (t + 1e-9 < next_time_) continue;
      next_time_ = (std::floor(t / step_ + 1e-9) + 1) * step_;
      std::vector<uchar> jpeg;
      if (!cv::imencode(".jpg", frame, jpeg, {cv::IMWRITE_JPEG_QUALITY, kJpegQuality})) {
        return DataLossError("frame " + std::to_string(source) + " of " + name_ +
                             " cannot be encoded as JPEG");
      }
      RecordedFrame f;
      f.index = taken_++;
      f.source = source;
      f.time_s = t;
      f.name = name_ + "#" + std::to_string(source);
      f.image.assign(jpeg.begin(), jpeg.end());
      return std::optional<RecordedFrame>(std::move(f));
    }
    return std::optional<RecordedFrame>();
  }

 private:
  cv::VideoCapture capture_;
  std::string name_;
  double step_;
  double video_fps_ = 0;
  double next_time_ = 0;
  int64_t read_ = 0, taken_ = 0;
};

}  // namespace

StatusOr<std::unique_ptr<FrameSource>> FrameSource::Open(const std::filesystem::path& input,
                                                         double fps) {
  if (!(fps > 0 && fps <= 1000)) {
    return InvalidArgumentError("the frame rate must be above 0 and at most 1000 frames/s");
  }
  std::error_code ec;
  if (!std::filesystem::exists(input, ec)) {
    return NotFoundError("no recording at " + input.string() +
                         "; give a video file or a folder of JPEG/PNG images");
  }
  if (std::filesystem::is_directory(input, ec)) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(input, ec)) {
      if (entry.is_regular_file() && IsImageFileName(entry.path())) files.push_back(entry.path());
    }
    if (ec) return InvalidArgumentError("cannot list " + input.string() + ": " + ec.message());
    if (files.empty()) {
      return InvalidArgumentError("the folder " + input.string() +
                                  " holds no .jpg, .jpeg or .png images");
    }
    std::sort(files.begin(), files.end());
    return std::unique_ptr<FrameSource>(new FolderSource(std::move(files), fps));
  }
  cv::VideoCapture capture(input.string());
  if (!capture.isOpened()) {
    return InvalidArgumentError(input.string() +
                                " cannot be opened as a video (OpenCV reads e.g. MP4/H.264, "
                                "AVI/MJPEG, MKV, WebM); give a video or a folder of images");
  }
  return std::unique_ptr<FrameSource>(
      new VideoSource(std::move(capture), input.filename().string(), fps));
}

}  // namespace kenning::vision
