#include "vision/camera_sweep.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kenning::vision {
namespace {

// A 200 × 100 greyscale photo whose pixel value is its column / 2, so a
// frame's first pixel tells where its window starts.
cv::Mat Ramp() {
  cv::Mat m(100, 200, CV_8UC1);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) m.at<uint8_t>(y, x) = static_cast<uint8_t>(x / 2);
  }
  return m;
}

TEST(CameraSweepTest, WindowsShrinkFromEightyToSeventyTwoPercent) {
  CameraSweepOptions o;
  o.brightness = 0;
  auto frames = SimulateCameraSweep(Ramp(), 3, o);
  ASSERT_TRUE(frames.ok()) << frames.status().ToString();
  ASSERT_EQ(frames->size(), 30u);
  EXPECT_EQ(frames->front().size(), cv::Size(160, 80));  // 0.8 × 200, 0.8 × 100
  EXPECT_EQ(frames->back().size(), cv::Size(144, 72));   // 0.8 × 0.9 = 0.72
  // A slow pan: consecutive windows start at most a few pixels apart (the
  // whole path spans at most the 40 pixels the first window leaves).
  for (size_t f = 1; f < frames->size(); ++f) {
    const int a = (*frames)[f - 1].at<uint8_t>(0, 0), b = (*frames)[f].at<uint8_t>(0, 0);
    EXPECT_LE(std::abs(a - b), 2) << "frame " << f;
  }
}

TEST(CameraSweepTest, TheSameSeedGivesTheSameFramesAndAnotherSeedAnotherPath) {
  auto one = SimulateCameraSweep(Ramp(), 11);
  auto two = SimulateCameraSweep(Ramp(), 11);
  auto other = SimulateCameraSweep(Ramp(), 12);
  ASSERT_TRUE(one.ok() && two.ok() && other.ok());
  bool differs = false;
  for (size_t f = 0; f < one->size(); ++f) {
    EXPECT_EQ(cv::norm((*one)[f], (*two)[f], cv::NORM_INF), 0.0);
    differs = differs || (*one)[f].size() != (*other)[f].size() ||
              cv::norm((*one)[f], (*other)[f], cv::NORM_INF) > 0;
  }
  EXPECT_TRUE(differs);
}

// A uniform grey 100: the first frame keeps it, the last is 100 × (1 ± 0.05).
TEST(CameraSweepTest, BrightnessDriftsByAtMostTheOption) {
  cv::Mat grey(50, 50, CV_8UC3, cv::Scalar(100, 100, 100));
  auto frames = SimulateCameraSweep(grey, 5);
  ASSERT_TRUE(frames.ok());
  EXPECT_EQ(frames->front().at<cv::Vec3b>(0, 0)[0], 100);
  const int last = frames->back().at<cv::Vec3b>(0, 0)[0];
  EXPECT_TRUE(last == 95 || last == 105) << last;
}

TEST(CameraSweepTest, RejectsAnEmptyPhotoAndOptionsOutOfRange) {
  EXPECT_EQ(SimulateCameraSweep(cv::Mat(), 1).status().code(), StatusCode::kInvalidArgument);
  CameraSweepOptions o;
  o.window = 1.5;
  EXPECT_EQ(SimulateCameraSweep(Ramp(), 1, o).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace kenning::vision
