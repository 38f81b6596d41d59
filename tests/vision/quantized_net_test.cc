#include "vision/quantized_net.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include <opencv2/imgcodecs.hpp>

#include "base/paths.h"
#include "vision/onnx_embedder.h"

namespace kenning::vision {
namespace {

constexpr int32_t kFloat = 1, kUint8 = 2, kInt8 = 3, kInt32 = 6;

OnnxTensor Constant(const std::string& name, int32_t type, std::vector<int64_t> dims,
                    std::vector<double> values) {
  return OnnxTensor{name, std::move(dims), type, std::move(values)};
}

OnnxNode Node(const std::string& op, const std::string& name, std::vector<std::string> inputs,
              const std::string& output) {
  OnnxNode n;
  n.op_type = op;
  n.name = name;
  n.inputs = std::move(inputs);
  n.outputs = {output};
  return n;
}

// A 2 × 2 image of 3 channels through QuantizeLinear (scale 0.5, uint8 zero
// point 128), a 1×1 QLinearConv to 2 channels (per-channel weight scales 0.1
// and 0.2, output scale 0.25, zero point 100), a QLinearAdd of that output
// with itself (output scale 0.25, zero point 100) and a global average pool
// (output scale 0.5, zero point 10), then a Reshape.
OnnxGraph TinyGraph() {
  OnnxGraph g;
  auto add = [&](OnnxTensor t) { g.initializers[t.name] = std::move(t); };
  add(Constant("in_s", kFloat, {}, {0.5}));
  add(Constant("in_z", kUint8, {}, {128}));
  add(Constant("w", kInt8, {2, 3, 1, 1}, {1, 2, 3, -1, 0, 1}));
  add(Constant("w_s", kFloat, {2}, {0.1, 0.2}));
  add(Constant("w_z", kInt8, {2}, {0, 0}));
  add(Constant("c_s", kFloat, {}, {0.25}));
  add(Constant("c_z", kUint8, {}, {100}));
  add(Constant("bias", kInt32, {2}, {10, -5}));
  add(Constant("p_s", kFloat, {}, {0.5}));
  add(Constant("p_z", kUint8, {}, {10}));
  g.nodes.push_back(Node("QuantizeLinear", "quantize", {"input", "in_s", "in_z"}, "xq"));
  OnnxNode conv = Node("QLinearConv", "conv",
                       {"xq", "in_s", "in_z", "w", "w_s", "w_z", "c_s", "c_z", "bias"}, "cq");
  conv.attributes["kernel_shape"].ints = {1, 1};
  g.nodes.push_back(conv);
  g.nodes.push_back(
      Node("QLinearAdd", "sum", {"cq", "c_s", "c_z", "cq", "c_s", "c_z", "c_s", "c_z"}, "sq"));
  g.nodes.push_back(Node("Shape", "shape", {"sq"}, "shape_out"));
  g.nodes.push_back(
      Node("QLinearGlobalAveragePool", "pool", {"sq", "c_s", "c_z", "p_s", "p_z"}, "pq"));
  g.nodes.push_back(Node("Reshape", "flat", {"pq", "shape_out"}, "out"));
  return g;
}

// NCHW: channel 0 then 1 then 2, pixels p0..p3. Divided by the scale 0.5
// and rounded half to even, then the zero point: channel 0 → 2, −2, 4,
// 0 (0.5 is a tie, to 0); channel 1 → 2 (1.5 → 2), 0, −2 (−2.5 → −2),
// 127 (200 saturates); channel 2 → 1, 1, 1, −128 (−200 saturates). These are
// int8 values with zero point 0 (the uint8 zero point 128, minus 128).
const std::vector<float> kInput = {1.0f,   -1.0f, 2.0f, 0.25f, 0.75f, 0.0f,
                                   -1.25f, 100.f, 0.5f, 0.5f,  0.5f,  -100.f};

StatusOr<std::vector<int8_t>> RunTo(const std::string& node) {
  KENNING_ASSIGN_OR_RETURN(std::unique_ptr<QuantizedNet> net,
                           QuantizedNet::Compile(TinyGraph(), node, 2, 2));
  KENNING_ASSIGN_OR_RETURN(std::span<const int8_t> out, net->Run(kInput));
  return std::vector<int8_t>(out.begin(), out.end());
}

TEST(QuantizedNetTest, ConvolutionFollowsQLinearConv) {
  // acc = Σ x·w + bias; out 0 weights (1, 2, 3), bias 10: 19, 11, 13, −120;
  // out 1 weights (−1, 0, 1), bias −5: −6, −2, −8, −133. Times
  // 0.5 × w_scale / 0.25 (0.2 and 0.4), rounded: 4, 2, 3, −24 and
  // −2, −1, −3, −53. Plus the zero point 100 (uint8), minus 128 for int8:
  // −24, −26, −25, −52 and −30, −29, −31, −81. NHWC order: pixel by pixel.
  StatusOr<std::vector<int8_t>> out = RunTo("conv");
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(*out, (std::vector<int8_t>{-24, -30, -26, -29, -25, -31, -52, -81}));
}

TEST(QuantizedNetTest, AdditionFollowsQLinearAddAndSaturates) {
  // (a − 100)·0.25 twice, over 0.25: twice the deviation, plus 100:
  // 108, 104, 106, 52 and 96, 98, 94, −6 (saturates at 0); minus 128.
  StatusOr<std::vector<int8_t>> out = RunTo("sum");
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(*out, (std::vector<int8_t>{-20, -32, -24, -30, -22, -34, -76, -128}));
}

TEST(QuantizedNetTest, PoolingAndReshapeFollowTheirDefinitions) {
  // Deviations from 100: 8, 4, 6, −48 (mean −7.5) and −4, −2, −6, −100
  // (−28); times 0.25 / 0.5: −3.75 → −4 and −14; plus 10: 6 and −4 (→ 0,
  // saturated); minus 128.
  StatusOr<std::vector<int8_t>> out = RunTo("flat");
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(*out, (std::vector<int8_t>{-122, -128}));
  StatusOr<std::vector<int8_t>> by_tensor = RunTo("out");
  ASSERT_TRUE(by_tensor.ok()) << by_tensor.status().ToString();
  EXPECT_EQ(*by_tensor, *out);
}

TEST(QuantizedNetTest, WhatItCannotCompileIsNamed) {
  OnnxGraph g = TinyGraph();
  g.nodes.insert(g.nodes.begin() + 1, Node("Relu", "relu", {"xq"}, "r"));
  StatusOr<std::unique_ptr<QuantizedNet>> net = QuantizedNet::Compile(g, "flat", 2, 2);
  ASSERT_FALSE(net.ok());
  EXPECT_EQ(net.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(net.status().message().find("operator Relu (node 'relu')"), std::string::npos)
      << net.status().ToString();
  EXPECT_NE(net.status().message().find("runtime \"opencv\""), std::string::npos);

  net = QuantizedNet::Compile(TinyGraph(), "onnx_node!nowhere", 2, 2);
  ASSERT_FALSE(net.ok());
  EXPECT_EQ(net.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(net.status().message().find("no node 'nowhere'"), std::string::npos);

  // Values no model should hold are refused before XNNPACK sees them.
  OnnxGraph stride = TinyGraph();
  stride.nodes[1].attributes["strides"].ints = {0, 1};
  OnnxGraph pads = TinyGraph();
  pads.nodes[1].attributes["pads"].ints = {1, 0, 0, 0};  // a pad as large as the 1×1 kernel
  OnnxGraph scale = TinyGraph();
  scale.initializers["c_s"].values = {0.0};
  OnnxGraph zero_point = TinyGraph();
  zero_point.initializers["c_z"].values = {300};
  for (const OnnxGraph* g : {&stride, &pads, &scale, &zero_point}) {
    net = QuantizedNet::Compile(*g, "flat", 2, 2);
    ASSERT_FALSE(net.ok());
    EXPECT_EQ(net.status().code(), StatusCode::kFailedPrecondition) << net.status().ToString();
    EXPECT_NE(net.status().message().find("out of range"), std::string::npos)
        << net.status().ToString();
  }
  EXPECT_EQ(QuantizedNet::Compile(TinyGraph(), "flat", 0, 2).status().code(),
            StatusCode::kInvalidArgument);

  StatusOr<std::unique_ptr<QuantizedNet>> ok = QuantizedNet::Compile(TinyGraph(), "flat", 2, 2);
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ((*ok)->Run(std::vector<float>(5)).status().code(), StatusCode::kInvalidArgument);
}

// The ONNX operators' definitions evaluated in double precision, one output
// value at a time, straight from the parsed graph: the yardstick for the
// shared MobileNetV2 (NCHW, uint8 activations as the model stores them).
class DefinitionInterpreter {
 public:
  explicit DefinitionInterpreter(const OnnxGraph& g) : g_(g) {}

  std::vector<double> Run(const std::vector<float>& nchw, const std::string& stop_tensor) {
    for (const OnnxNode& n : g_.nodes) {
      if (n.op_type == "QuantizeLinear") {
        Tensor t{3, 224, 224, {}};
        const double s = Value(n.inputs[1]), z = Value(n.inputs[2]);
        for (float v : nchw) t.v.push_back(Saturate(std::nearbyint(v / s) + z));
        tensors_[n.outputs[0]] = t;
      } else if (n.op_type == "QLinearConv") {
        tensors_[n.outputs[0]] = Conv(n);
      } else if (n.op_type == "QLinearAdd") {
        const Tensor& a = tensors_.at(n.inputs[0]);
        const Tensor& b = tensors_.at(n.inputs[3]);
        Tensor y{a.c, a.h, a.w, {}};
        for (size_t i = 0; i < a.v.size(); ++i) {
          const double sum = (a.v[i] - Value(n.inputs[2])) * Value(n.inputs[1]) +
                             (b.v[i] - Value(n.inputs[5])) * Value(n.inputs[4]);
          y.v.push_back(Saturate(std::nearbyint(sum / Value(n.inputs[6])) + Value(n.inputs[7])));
        }
        tensors_[n.outputs[0]] = y;
      } else if (n.op_type == "QLinearGlobalAveragePool") {
        const Tensor& x = tensors_.at(n.inputs[0]);
        Tensor y{x.c, 1, 1, {}};
        for (int c = 0; c < x.c; ++c) {
          double sum = 0;
          for (int i = 0; i < x.h * x.w; ++i) sum += x.v[c * x.h * x.w + i] - Value(n.inputs[2]);
          const double mean = sum / (x.h * x.w) * Value(n.inputs[1]) / Value(n.inputs[3]);
          y.v.push_back(Saturate(std::nearbyint(mean) + Value(n.inputs[4])));
        }
        tensors_[n.outputs[0]] = y;
      } else if (n.op_type == "Reshape") {
        tensors_[n.outputs[0]] = tensors_.at(n.inputs[0]);
      }
      if (n.outputs[0] == stop_tensor) return tensors_.at(stop_tensor).v;
    }
    return {};
  }

 private:
  struct Tensor {
    int c, h, w;
    std::vector<double> v;
  };
  double Value(const std::string& name) const { return g_.Initializer(name)->values.at(0); }
  static double Saturate(double q) { return std::clamp(q, 0.0, 255.0); }

  Tensor Conv(const OnnxNode& n) {
    const Tensor& x = tensors_.at(n.inputs[0]);
    const OnnxTensor& w = *g_.Initializer(n.inputs[3]);
    const OnnxTensor& ws = *g_.Initializer(n.inputs[4]);
    const OnnxTensor* bias = g_.Initializer(n.inputs[8]);
    const int groups = static_cast<int>(n.Int("group", 1));
    const int cout = static_cast<int>(w.dims[0]), gic = static_cast<int>(w.dims[1]);
    const int kh = static_cast<int>(w.dims[2]), kw = static_cast<int>(w.dims[3]);
    const std::vector<int64_t> pads = n.Ints("pads", {0, 0, 0, 0});
    const std::vector<int64_t> strides = n.Ints("strides", {1, 1});
    const int oh = static_cast<int>((x.h + pads[0] + pads[2] - kh) / strides[0] + 1);
    const int ow = static_cast<int>((x.w + pads[1] + pads[3] - kw) / strides[1] + 1);
    const double xz = Value(n.inputs[2]), xs = Value(n.inputs[1]);
    const double ys = Value(n.inputs[6]), yz = Value(n.inputs[7]);
    Tensor y{cout, oh, ow, std::vector<double>(static_cast<size_t>(cout) * oh * ow)};
    for (int o = 0; o < cout; ++o) {
      const int g = o / (cout / groups);
      for (int yy = 0; yy < oh; ++yy) {
        for (int xx = 0; xx < ow; ++xx) {
          double acc = bias ? bias->values[o] : 0;
          for (int i = 0; i < gic; ++i) {
            for (int ky = 0; ky < kh; ++ky) {
              const int sy = static_cast<int>(yy * strides[0] - pads[0]) + ky;
              if (sy < 0 || sy >= x.h) continue;
              for (int kx = 0; kx < kw; ++kx) {
                const int sx = static_cast<int>(xx * strides[1] - pads[1]) + kx;
                if (sx < 0 || sx >= x.w) continue;
                const double xv = x.v[((g * gic + i) * x.h + sy) * x.w + sx] - xz;
                acc += xv * w.values[((o * gic + i) * kh + ky) * kw + kx];
              }
            }
          }
          const double scale = xs * ws.values[ws.values.size() == 1 ? 0 : o] / ys;
          y.v[(o * oh + yy) * ow + xx] = Saturate(std::nearbyint(acc * scale) + yz);
        }
      }
    }
    return y;
  }

  const OnnxGraph& g_;
  std::map<std::string, Tensor> tensors_;
};

// The shared MobileNetV2 on scene15 photos: XNNPACK's embedding against the
// definitions above, level by level. forest/image_0107 is a photo where
// OpenCV 4.6's DNN is 19 levels off on some entries (docs/benchmarks.md).
TEST(QuantizedNetTest, MobileNetV2FollowsTheOperatorDefinitions) {
  auto model = FindSharedData("models/mobilenetv2-12-int8.onnx");
  auto scene15 = FindSharedData("datasets/scene15");
  if (!model || !scene15) GTEST_SKIP() << "no shared MobileNetV2 or scene15 (set KENNING_SHARED)";
  std::ifstream in(*model, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  StatusOr<OnnxGraph> g = ParseOnnxModel(bytes);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  StatusOr<std::unique_ptr<QuantizedNet>> net =
      QuantizedNet::Compile(*g, "onnx_node!Reshape_103", 224, 224);
  ASSERT_TRUE(net.ok()) << net.status().ToString();
  StatusOr<OnnxEmbedderConfig> config = MobileNetV2Config();
  ASSERT_TRUE(config.ok());
  config->runtime = OnnxEmbedderConfig::Runtime::kOpenCv;  // for its Preprocess only
  StatusOr<std::unique_ptr<OnnxEmbedder>> embedder = OnnxEmbedder::Create(*config);
  ASSERT_TRUE(embedder.ok()) << embedder.status().ToString();
  for (const char* name : {"train/forest/image_0107.jpg", "train/bedroom/image_0003.jpg"}) {
    cv::Mat image = cv::imread((*scene15 / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << name;
    StatusOr<cv::Mat> blob = (*embedder)->Preprocess(image);
    ASSERT_TRUE(blob.ok());
    std::vector<float> input(blob->ptr<float>(), blob->ptr<float>() + blob->total());
    StatusOr<std::span<const int8_t>> out = (*net)->Run(input);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    std::vector<double> expected = DefinitionInterpreter(*g).Run(input, "472_quantized");
    ASSERT_EQ(expected.size(), out->size());
    int off = 0;
    for (size_t i = 0; i < expected.size(); ++i) {
      off += std::abs((*out)[i] + 128 - expected[i]) > 0.5;  // uint8 = int8 + 128
    }
    EXPECT_EQ(off, 0) << name << ": " << off << " of 1280 entries differ";
  }
}

}  // namespace
}  // namespace kenning::vision
