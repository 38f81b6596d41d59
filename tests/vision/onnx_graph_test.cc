#include "vision/onnx_graph.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>

#include "base/paths.h"

namespace kenning::vision {
namespace {

// Protobuf wire format, written out by hand from the encoding rules: a key is
// the varint (field << 3 | wire type); wire type 0 varint, 2 length-delimited,
// 5 four bytes.
class Encoder {
 public:
  Encoder& Varint(uint64_t v) {
    while (v >= 0x80) {
      bytes.push_back(static_cast<uint8_t>(v | 0x80));
      v >>= 7;
    }
    bytes.push_back(static_cast<uint8_t>(v));
    return *this;
  }
  Encoder& Key(int field, int wire) { return Varint(static_cast<uint64_t>(field << 3 | wire)); }
  Encoder& Int(int field, int64_t v) { return Key(field, 0).Varint(static_cast<uint64_t>(v)); }
  Encoder& Bytes(int field, const std::vector<uint8_t>& b) {
    Key(field, 2).Varint(b.size());
    bytes.insert(bytes.end(), b.begin(), b.end());
    return *this;
  }
  Encoder& Text(int field, const std::string& s) {
    return Bytes(field, std::vector<uint8_t>(s.begin(), s.end()));
  }
  Encoder& Message(int field, const Encoder& e) { return Bytes(field, e.bytes); }
  Encoder& Float(int field, float f) {
    Key(field, 5);
    uint8_t b[4];
    std::memcpy(b, &f, 4);
    bytes.insert(bytes.end(), b, b + 4);
    return *this;
  }
  std::vector<uint8_t> bytes;
};

std::vector<uint8_t> LittleEndianFloats(std::initializer_list<float> values) {
  std::vector<uint8_t> out;
  for (float f : values) {
    uint8_t b[4];
    std::memcpy(b, &f, 4);
    out.insert(out.end(), b, b + 4);
  }
  return out;
}

// A model with one Conv node (two inputs, an int attribute, a float
// attribute and an int list, unpacked and packed) and four initializers, one
// for each way ONNX stores values: packed float_data, raw int8, int32_data
// holding a uint8 and a negative int8 (sign-extended varint), raw floats.
std::vector<uint8_t> SmallModel() {
  Encoder node;
  node.Text(1, "x").Text(1, "w").Text(2, "y").Text(3, "conv0").Text(4, "Conv").Text(7, "ai.onnx");
  node.Message(5, Encoder().Text(1, "group").Int(3, 4).Int(20, 2));
  node.Message(5, Encoder().Text(1, "alpha").Float(2, 0.5f).Int(20, 1));
  node.Message(5, Encoder().Text(1, "pads").Int(8, 1).Int(8, 2).Int(20, 7));
  node.Message(5, Encoder().Text(1, "strides").Bytes(8, {2, 3}).Int(20, 7));
  Encoder w;  // dims [2], float, float_data packed
  w.Int(1, 2).Int(2, 1).Bytes(4, LittleEndianFloats({1.5f, -2.0f})).Text(8, "w");
  Encoder b;  // dims [3], int8, raw
  b.Int(1, 3).Int(2, 3).Text(8, "b").Bytes(9, {0x01, 0xff, 0x7f});
  Encoder z;  // scalar uint8 200 and, in another, int8 -3 in int32_data
  z.Int(2, 2).Int(5, 200).Text(8, "z");
  Encoder n;
  n.Int(1, 1).Int(2, 3).Int(5, -3).Text(8, "n");
  Encoder m;  // dims [1, 2] as packed dims, raw floats
  m.Bytes(1, {1, 2}).Int(2, 1).Text(8, "m").Bytes(9, LittleEndianFloats({0.25f, 8.0f}));
  Encoder graph;
  graph.Text(2, "g").Message(1, node).Message(5, w).Message(5, b).Message(5, z).Message(5, n);
  graph.Message(5, m);
  Encoder model;
  model.Int(1, 7).Text(2, "producer").Message(7, graph);
  return model.bytes;
}

TEST(OnnxGraphTest, ReadsNodesAttributesAndEveryValueEncoding) {
  StatusOr<OnnxGraph> g = ParseOnnxModel(SmallModel());
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  ASSERT_EQ(g->nodes.size(), 1u);
  const OnnxNode& node = g->nodes[0];
  EXPECT_EQ(node.name, "conv0");
  EXPECT_EQ(node.op_type, "Conv");
  EXPECT_EQ(node.domain, "ai.onnx");
  EXPECT_EQ(node.inputs, (std::vector<std::string>{"x", "w"}));
  EXPECT_EQ(node.outputs, (std::vector<std::string>{"y"}));
  EXPECT_EQ(node.Int("group", 1), 4);
  EXPECT_EQ(node.Int("missing", 9), 9);
  EXPECT_FLOAT_EQ(node.attributes.at("alpha").f, 0.5f);
  EXPECT_EQ(node.Ints("pads", {}), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(node.Ints("strides", {}), (std::vector<int64_t>{2, 3}));

  ASSERT_EQ(g->initializers.size(), 5u);
  EXPECT_EQ(g->Initializer("w")->values, (std::vector<double>{1.5, -2.0}));
  EXPECT_EQ(g->Initializer("b")->values, (std::vector<double>{1, -1, 127}));
  EXPECT_EQ(g->Initializer("z")->values, (std::vector<double>{200}));
  EXPECT_EQ(g->Initializer("z")->Count(), 1);
  EXPECT_EQ(g->Initializer("n")->values, (std::vector<double>{-3}));
  EXPECT_EQ(g->Initializer("m")->dims, (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(g->Initializer("m")->values, (std::vector<double>{0.25, 8.0}));
  EXPECT_EQ(g->Initializer("absent"), nullptr);
}

TEST(OnnxGraphTest, TruncatedOrInconsistentModelsAreDataLoss) {
  std::vector<uint8_t> bytes = SmallModel();
  for (size_t cut : {bytes.size() - 1, bytes.size() / 2, size_t{3}}) {
    StatusOr<OnnxGraph> g = ParseOnnxModel(std::span<const uint8_t>(bytes.data(), cut));
    ASSERT_FALSE(g.ok()) << "cut at " << cut;
    EXPECT_EQ(g.status().code(), StatusCode::kDataLoss);
    EXPECT_NE(g.status().message().find(".onnx model"), std::string::npos) << g.status().ToString();
  }
  // dims [3] but two values
  Encoder t;
  t.Int(1, 3).Int(2, 1).Bytes(4, LittleEndianFloats({1, 2})).Text(8, "short");
  Encoder model;
  model.Message(7, Encoder().Message(5, t));
  StatusOr<OnnxGraph> g = ParseOnnxModel(model.bytes);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(g.status().message().find("'short' holds 2 values but its dims say 3"),
            std::string::npos)
      << g.status().ToString();
  // a negative dimension whose product still matches the values
  Encoder negative;
  negative.Int(1, -1).Int(1, -2).Int(2, 1).Bytes(4, LittleEndianFloats({1, 2})).Text(8, "neg");
  Encoder with_negative;
  with_negative.Message(7, Encoder().Message(5, negative));
  g = ParseOnnxModel(with_negative.bytes);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(g.status().message().find("negative or too large"), std::string::npos);
  // an int8 tensor whose int32_data holds 229
  Encoder wide;
  wide.Int(1, 1).Int(2, 3).Int(5, 229).Text(8, "wide");
  Encoder with_wide;
  with_wide.Message(7, Encoder().Message(5, wide));
  g = ParseOnnxModel(with_wide.bytes);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.status().message().find("outside its 8-bit type"), std::string::npos);
  // no graph at all
  EXPECT_EQ(ParseOnnxModel(Encoder().Int(1, 7).bytes).status().code(), StatusCode::kDataLoss);
}

// The shared model, counted independently with the onnx Python package:
// 73 nodes (52 QLinearConv, 11 QLinearAdd, 2 DequantizeLinear, one each of
// QuantizeLinear, QLinearGlobalAveragePool, Shape, Gather, Unsqueeze,
// Concat, Reshape, QLinearMatMul) and 348 initializers; the input's scale
// 0.018658448 and uint8 zero point 114.
TEST(OnnxGraphTest, ReadsTheSharedMobileNetV2) {
  auto path = FindSharedData("models/mobilenetv2-12-int8.onnx");
  if (!path) GTEST_SKIP() << "no shared MobileNetV2 model (set KENNING_SHARED)";
  std::ifstream in(*path, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  StatusOr<OnnxGraph> g = ParseOnnxModel(bytes);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  std::map<std::string, int> ops;
  for (const OnnxNode& n : g->nodes) ops[n.op_type] += 1;
  EXPECT_EQ(g->nodes.size(), 73u);
  EXPECT_EQ(ops["QLinearConv"], 52);
  EXPECT_EQ(ops["QLinearAdd"], 11);
  EXPECT_EQ(ops["DequantizeLinear"], 2);
  EXPECT_EQ(g->initializers.size(), 348u);
  EXPECT_FLOAT_EQ(static_cast<float>(g->Initializer("input_scale")->values.at(0)), 0.018658448f);
  EXPECT_EQ(g->Initializer("input_zero_point")->values.at(0), 114);
  EXPECT_EQ(g->Initializer("input_zero_point")->data_type, 2);
}

}  // namespace
}  // namespace kenning::vision
