#include "vision/gist_embedder.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/paths.h"
#include "vision/embedder_factory.h"

namespace kenning::vision {
namespace {

// Sinusoidal stripes of `period` pixels; vertical stripes vary along x.
cv::Mat Stripes(int size, double period, bool vertical) {
  cv::Mat img(size, size, CV_8UC1);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      double t = 2 * CV_PI * (vertical ? x : y) / period;
      img.at<uchar>(y, x) = cv::saturate_cast<uchar>(128 + 100 * std::sin(t));
    }
  }
  return img;
}

cv::Mat Noise(int size, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat img(size, size, CV_8UC3);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 2.0);
  return img;
}

// Summed texture energy per orientation (over scales and cells).
std::vector<float> OrientationEnergy(const search::Vector& v) {
  std::vector<float> e(GistEmbedder::kOrientations, 0.0f);
  for (int s = 0; s < GistEmbedder::kScales; ++s) {
    for (int j = 0; j < GistEmbedder::kOrientations; ++j) {
      e[j] += v.segment((s * GistEmbedder::kOrientations + j) * 16, 16).sum();
    }
  }
  return e;
}

TEST(GistEmbedderTest, ShapeIs512TexturePlus48Colour) {
  GistEmbedder g;
  EXPECT_EQ(g.dim(), 560);
  StatusOr<search::Vector> v = g.Embed(Noise(200, 1));
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->size(), 560);
  EXPECT_TRUE(v->allFinite());
  EXPECT_GE(v->head(512).minCoeff(), 0.0f);  // magnitudes
}

TEST(GistEmbedderTest, IsDeterministic) {
  GistEmbedder a, b;
  cv::Mat img = Noise(160, 7);
  EXPECT_EQ(*a.Embed(img), *a.Embed(img));
  EXPECT_EQ(*a.Embed(img), *b.Embed(img));
}

// A uniform mid-grey image: BGR (128,128,128) has L* = 116·(Y^(1/3)) − 16
// with Y = ((128/255 + 0.055)/1.055)^2.4 = 0.2158, so L* = 53.59 and a* = b*
// = 0. With weight 0.5 and /100 every L entry is 0.268, every a, b entry 0.
TEST(GistEmbedderTest, ColourBlockOfUniformGreyIsItsLightness) {
  GistEmbedder g;
  StatusOr<search::Vector> v = g.Embed(cv::Mat(64, 64, CV_8UC3, cv::Scalar(128, 128, 128)));
  ASSERT_TRUE(v.ok());
  for (int cell = 0; cell < 16; ++cell) {
    EXPECT_NEAR((*v)[512 + cell * 3], 0.2680f, 0.002f);
    EXPECT_NEAR((*v)[512 + cell * 3 + 1], 0.0f, 0.002f);
    EXPECT_NEAR((*v)[512 + cell * 3 + 2], 0.0f, 0.002f);
  }
}

// Rotating the stripes by 90° moves the dominant orientation by 90°, i.e. by
// 4 of the 8 orientation steps of π/8.
TEST(GistEmbedderTest, RotatedStripesShiftDominantOrientationByFour) {
  GistEmbedder g;
  std::vector<float> v = OrientationEnergy(*g.Embed(Stripes(128, 8, true)));
  std::vector<float> h = OrientationEnergy(*g.Embed(Stripes(128, 8, false)));
  int jv = static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
  int jh = static_cast<int>(std::max_element(h.begin(), h.end()) - h.begin());
  EXPECT_EQ((jv - jh + 8) % 8, 4) << "vertical " << jv << " horizontal " << jh;
}

TEST(GistEmbedderTest, ShiftedImageIsNearAndOtherSceneFar) {
  GistEmbedder g;
  cv::Mat base = Noise(200, 3);
  cv::Mat a = base(cv::Rect(0, 0, 180, 180));
  cv::Mat shifted = base(cv::Rect(3, 2, 180, 180));
  cv::Mat other = Stripes(180, 12, true);
  search::Vector va = *g.Embed(a), vs = *g.Embed(shifted), vo = *g.Embed(other);
  EXPECT_LT((va - vs).norm(), 0.25f * (va - vo).norm());
}

TEST(GistEmbedderTest, ShiftedSceneNearerThanOtherClass) {
  auto scenes = FindSharedData("datasets/scene15/test");
  if (!scenes) GTEST_SKIP() << "needs datasets/scene15 under " << SharedDataPath();
  cv::Mat coast = cv::imread((*scenes / "coast/image_0006.jpg").string());
  cv::Mat kitchen = cv::imread((*scenes / "kitchen/image_0001.jpg").string());
  ASSERT_FALSE(coast.empty());
  ASSERT_FALSE(kitchen.empty());
  GistEmbedder g;
  search::Vector a = *g.Embed(coast(cv::Rect(0, 0, 240, 240)));
  search::Vector s = *g.Embed(coast(cv::Rect(4, 4, 240, 240)));
  search::Vector k = *g.Embed(kitchen);
  EXPECT_LT((a - s).norm(), 0.5f * (a - k).norm());
}

TEST(GistEmbedderTest, EmptyImageIsInvalidArgument) {
  EXPECT_EQ(GistEmbedder().Embed(cv::Mat()).status().code(), StatusCode::kInvalidArgument);
}

TEST(EmbedderFactoryTest, MakesGistAndRejectsUnknownNames) {
  StatusOr<std::unique_ptr<VisualEmbedder>> g = MakeEmbedder("gist");
  ASSERT_TRUE(g.ok());
  EXPECT_EQ((*g)->name(), "gist");
  EXPECT_EQ(MakeEmbedder("resnet").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeEmbedder("/nonexistent/config.json").status().code(), StatusCode::kNotFound);
}

TEST(EmbedderFactoryTest, MakesMobileNetV2FromSharedData) {
  if (!FindSharedData("models/mobilenetv2-12-int8.onnx")) {
    GTEST_SKIP() << "needs models/mobilenetv2-12-int8.onnx under " << SharedDataPath();
  }
  StatusOr<std::unique_ptr<VisualEmbedder>> m = MakeEmbedder("mobilenetv2");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ((*m)->dim(), 1280);
}

}  // namespace
}  // namespace kenning::vision
