#include "vision/onnx_embedder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/paths.h"
#include "vision/image_decoder.h"
#include "vision/onnx_graph.h"
#include "vision/quantized_net.h"

namespace kenning::vision {
namespace {

constexpr char kModel[] = "models/mobilenetv2-12-int8.onnx";

class OnnxEmbedderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!FindSharedData(kModel) || !FindSharedData("datasets/scene15")) return;
    StatusOr<OnnxEmbedderConfig> config = MobileNetV2Config();
    ASSERT_TRUE(config.ok()) << config.status().ToString();
    StatusOr<std::unique_ptr<OnnxEmbedder>> e = OnnxEmbedder::Create(*config);
    ASSERT_TRUE(e.ok()) << e.status().ToString();
    embedder_ = std::move(*e).release();
  }
  static void TearDownTestSuite() {
    delete embedder_;
    embedder_ = nullptr;
  }
  void SetUp() override {
    if (embedder_ == nullptr) {
      GTEST_SKIP() << "needs " << kModel << " and datasets/scene15 under " << SharedDataPath()
                   << " (set KENNING_SHARED)";
    }
  }
  static cv::Mat Scene(const std::string& relative) {
    return cv::imread((SharedDataPath() / "datasets/scene15" / relative).string(),
                      cv::IMREAD_COLOR);
  }
  static OnnxEmbedder* embedder_;
};
OnnxEmbedder* OnnxEmbedderTest::embedder_ = nullptr;

// The input blob built independently of OnnxEmbedder::Preprocess: scene15
// images are 256×256 or similar; shorter side to 224 (area averaging when
// shrinking, bilinear when enlarging) then centre crop, RGB,
// /255, ImageNet mean/std, NCHW.
cv::Mat ReferenceBlob(const cv::Mat& bgr) {
  double f = 224.0 / std::min(bgr.cols, bgr.rows);
  cv::Mat r;
  cv::resize(bgr, r,
             cv::Size(std::max(224, (int)std::lround(bgr.cols * f)),
                      std::max(224, (int)std::lround(bgr.rows * f))),
             0, 0, f < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Mat crop = r(cv::Rect((r.cols - 224) / 2, (r.rows - 224) / 2, 224, 224));
  const float mean[3] = {0.485f, 0.456f, 0.406f}, sd[3] = {0.229f, 0.224f, 0.225f};
  int shape[4] = {1, 3, 224, 224};
  cv::Mat blob(4, shape, CV_32F);
  for (int c = 0; c < 3; ++c) {
    for (int y = 0; y < 224; ++y) {
      for (int x = 0; x < 224; ++x) {
        float v = crop.at<cv::Vec3b>(y, x)[2 - c] / 255.0f;  // BGR -> RGB
        blob.ptr<float>(0, c)[y * 224 + x] = (v - mean[c]) / sd[c];
      }
    }
  }
  return blob;
}

TEST_F(OnnxEmbedderTest, HasDimensionAndVersion) {
  EXPECT_EQ(embedder_->dim(), 1280);
  EXPECT_EQ(embedder_->name(), "mobilenetv2");
  // README: sha256 83530ad8…9f54f
  EXPECT_EQ(embedder_->version().rfind("mobilenetv2/onnx:83530ad8", 0), 0u) << embedder_->version();
}

// Direct cv::dnn forward of Reshape_103 on the same images, dequantised by
// hand with (v + 128) * 0.019110054: the default runtime (XNNPACK) gives
// OpenCV DNN's numbers on these photos. Tolerance: one int8 step (0.0192) on any
// entry, since float rounding in preprocessing may move a value across a
// quantisation boundary, and at least 99% of entries identical.
TEST_F(OnnxEmbedderTest, MatchesDirectOpenCvForward) {
  cv::dnn::Net net = cv::dnn::readNet((SharedDataPath() / kModel).string());
  for (const char* name : {"train/coast/image_0001.jpg", "train/kitchen/image_0002.jpg",
                           "test/forest/image_0003.jpg"}) {
    cv::Mat img = Scene(name);
    ASSERT_FALSE(img.empty()) << name;
    net.setInput(ReferenceBlob(img));
    cv::Mat out = net.forward("onnx_node!Reshape_103");
    ASSERT_EQ(out.type(), CV_8S);
    ASSERT_EQ(out.total(), 1280u);
    StatusOr<search::Vector> v = embedder_->Embed(img);
    ASSERT_TRUE(v.ok()) << v.status().ToString();
    int same = 0;
    for (int i = 0; i < 1280; ++i) {
      float expected = (out.ptr<int8_t>()[i] + 128) * 0.019110054f;
      EXPECT_NEAR((*v)[i], expected, 0.0192f) << name << " index " << i;
      same += std::abs((*v)[i] - expected) < 1e-6f;
    }
    EXPECT_GE(same, 1267) << name;
  }
}

// Embed quantises the resized pixels in one pass; Preprocess's float blob
// through QuantizedNet::Run is the same arithmetic step by step. Both give
// the same 1,280 values on the first 4 photos of every scene15 train class.
TEST_F(OnnxEmbedderTest, TheOnePassInputEqualsPreprocessStepByStep) {
  std::ifstream in(SharedDataPath() / "models/mobilenetv2-12-int8.onnx", std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  StatusOr<OnnxGraph> graph = ParseOnnxModel(bytes);
  ASSERT_TRUE(graph.ok());
  StatusOr<std::unique_ptr<QuantizedNet>> net =
      QuantizedNet::Compile(*graph, "onnx_node!Reshape_103", 224, 224);
  ASSERT_TRUE(net.ok()) << net.status().ToString();
  int photos = 0;
  for (const auto& env :
       std::filesystem::directory_iterator(SharedDataPath() / "datasets/scene15/train")) {
    std::vector<std::filesystem::path> files;
    for (const auto& f : std::filesystem::directory_iterator(env.path())) files.push_back(f.path());
    std::sort(files.begin(), files.end());
    for (size_t i = 0; i < std::min<size_t>(4, files.size()); ++i, ++photos) {
      cv::Mat image = cv::imread(files[i].string(), cv::IMREAD_COLOR);
      StatusOr<search::Vector> fused = embedder_->Embed(image);
      ASSERT_TRUE(fused.ok()) << fused.status().ToString();
      StatusOr<cv::Mat> blob = embedder_->Preprocess(image);
      ASSERT_TRUE(blob.ok());
      StatusOr<std::span<const int8_t>> out =
          (*net)->Run(std::span<const float>(blob->ptr<float>(), blob->total()));
      ASSERT_TRUE(out.ok());
      for (int k = 0; k < 1280; ++k) {
        ASSERT_EQ((*fused)[k], static_cast<float>(((*out)[k] + 128.0) * 0.019110054))
            << files[i] << " index " << k;
      }
    }
  }
  EXPECT_EQ(photos, 60);
}

// ImageNet-1k indices (the standard synset order): 970 alp, 972 cliff,
// 975 lakeside, 976 promontory, 977 sandbar, 978 seashore, 979 valley,
// 980 volcano. A coast or mountain photo should land among these landscapes.
TEST_F(OnnxEmbedderTest, TopClassOfCoastAndMountainIsALandscape) {
  const std::set<int> landscapes = {970, 972, 975, 976, 977, 978, 979, 980};
  for (const char* name : {"test/coast/image_0006.jpg", "test/mountain/image_0028.jpg"}) {
    StatusOr<OnnxEmbedder::Outputs> out = embedder_->EmbedWithLogits(Scene(name));
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    ASSERT_EQ(out->logits.size(), 1000);
    Eigen::Index top = 0;
    out->logits.maxCoeff(&top);
    EXPECT_TRUE(landscapes.count(static_cast<int>(top))) << name << " top-1 class " << top;
  }
}

// scene15's photos are greyscale JPEGs, decoded to one channel; their
// embeddings equal, bit for bit, those of the same pixels in three equal
// channels, for a photo the embedder shrinks (256 × 256) and one it enlarges
// (220 × 293: the shorter side below the network's 224).
TEST_F(OnnxEmbedderTest, GreyscaleInputEqualsExpandedBgr) {
  for (const char* name : {"train/coast/image_0001.jpg", "train/kitchen/image_0002.jpg"}) {
    StatusOr<cv::Mat> grey = ReadImageFile(SharedDataPath() / "datasets/scene15" / name);
    ASSERT_TRUE(grey.ok()) << grey.status().ToString();
    ASSERT_EQ(grey->type(), CV_8UC1) << name;
    cv::Mat bgr;
    cv::cvtColor(*grey, bgr, cv::COLOR_GRAY2BGR);
    StatusOr<search::Vector> a = embedder_->Embed(*grey), b = embedder_->Embed(bgr);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(*a, *b) << name;
  }
}

TEST_F(OnnxEmbedderTest, EmptyImageIsInvalidArgument) {
  EXPECT_EQ(embedder_->Embed(cv::Mat()).status().code(), StatusCode::kInvalidArgument);
}

TEST(OnnxEmbedderConfigTest, ShippedFileMatchesBuiltIn) {
  std::ifstream in(std::string(KENNING_SOURCE_DIR) + "/vision/models/mobilenetv2.json");
  ASSERT_TRUE(in);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(nlohmann::json::parse(text.str()), nlohmann::json::parse(MobileNetV2ConfigJson()));
}

TEST(OnnxEmbedderConfigTest, RejectsBadConfigs) {
  EXPECT_EQ(ParseOnnxEmbedderConfig("{", {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ParseOnnxEmbedderConfig(R"({"name":"x","embedding_layer":"l"})", {}).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(ParseOnnxEmbedderConfig(
                R"({"name":"x","model":"/nonexistent.onnx","embedding_layer":"l"})", {})
                .status()
                .code(),
            StatusCode::kNotFound);
  EXPECT_EQ(ParseOnnxEmbedderConfig(
                R"({"name":"x","model":"m.onnx","embedding_layer":"l","std":[1,0,1]})", {})
                .status()
                .code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(ParseOnnxEmbedderConfig(
                R"({"name":"x","model":"m.onnx","embedding_layer":"l","channel_order":"GRB"})", {})
                .status()
                .code(),
            StatusCode::kInvalidArgument);
  StatusOr<OnnxEmbedderConfig> runtime = ParseOnnxEmbedderConfig(
      R"({"name":"x","model":"m.onnx","embedding_layer":"l","runtime":"tflite"})", {});
  EXPECT_EQ(runtime.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(runtime.status().message().find("\"auto\", \"xnnpack\" or \"opencv\""),
            std::string::npos)
      << runtime.status().ToString();
}

// The default runtime is XNNPACK for the shared int8 model and says so in the
// version, so vectors of the two runtimes are never compared; "opencv" keeps
// OpenCV DNN and the version without the suffix.
TEST_F(OnnxEmbedderTest, TheRuntimeIsChosenAndNamedInTheVersion) {
  EXPECT_STREQ(embedder_->runtime(), "xnnpack");
  EXPECT_EQ(embedder_->version().substr(embedder_->version().size() - 8), "/xnnpack");
  StatusOr<OnnxEmbedderConfig> config = MobileNetV2Config();
  ASSERT_TRUE(config.ok());
  config->runtime = OnnxEmbedderConfig::Runtime::kOpenCv;
  StatusOr<std::unique_ptr<OnnxEmbedder>> opencv = OnnxEmbedder::Create(*config);
  ASSERT_TRUE(opencv.ok()) << opencv.status().ToString();
  EXPECT_STREQ((*opencv)->runtime(), "opencv");
  EXPECT_EQ((*opencv)->version() + "/xnnpack", embedder_->version());
  // A layer XNNPACK's compiler cannot reach (the logits, after QLinearMatMul):
  // "auto" falls back to OpenCV DNN, "xnnpack" refuses and says why.
  config->embedding_layer = "output";
  config->dequantize.reset();
  config->dim = 1000;
  config->runtime = OnnxEmbedderConfig::Runtime::kAuto;
  StatusOr<std::unique_ptr<OnnxEmbedder>> fallback = OnnxEmbedder::Create(*config);
  ASSERT_TRUE(fallback.ok()) << fallback.status().ToString();
  EXPECT_STREQ((*fallback)->runtime(), "opencv");
  config->runtime = OnnxEmbedderConfig::Runtime::kXnnpack;
  StatusOr<std::unique_ptr<OnnxEmbedder>> forced = OnnxEmbedder::Create(*config);
  ASSERT_FALSE(forced.ok());
  EXPECT_NE(forced.status().message().find("QLinearMatMul"), std::string::npos)
      << forced.status().ToString();
}

}  // namespace
}  // namespace kenning::vision
