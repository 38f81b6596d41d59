#ifndef KENNING_VISION_ONNX_GRAPH_H_
#define KENNING_VISION_ONNX_GRAPH_H_

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "base/status_or.h"

namespace kenning::vision {

//! The parts of an ONNX model (onnx.proto3, ModelProto) that QuantizedNet
//! compiles: the graph's nodes in file order and its initializers. Read with a
//! small protobuf wire-format decoder; fields it does not know are skipped.

//! One initializer, its values decoded from raw_data or the typed fields.
struct OnnxTensor {
  //! TensorProto.DataType codes this reader decodes.
  static constexpr int32_t kFloat = 1, kUint8 = 2, kInt8 = 3, kInt32 = 6, kInt64 = 7, kDouble = 11;

  std::string name;
  std::vector<int64_t> dims;
  int32_t data_type = 0;       //!< TensorProto.DataType (the codes above)
  std::vector<double> values;  //!< every element, in row-major order

  //! Number of elements the dims describe (1 for a scalar).
  int64_t Count() const;
};

//! One attribute of a node: the integer, float or integer-list forms.
struct OnnxAttribute {
  int64_t i = 0;
  float f = 0;
  std::vector<int64_t> ints;
};

struct OnnxNode {
  std::string name;
  std::string op_type;
  std::string domain;
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::map<std::string, OnnxAttribute> attributes;

  //! The attribute's integer list, or `fallback` when absent.
  std::vector<int64_t> Ints(const std::string& attribute, std::vector<int64_t> fallback) const;
  int64_t Int(const std::string& attribute, int64_t fallback) const;
};

struct OnnxGraph {
  std::vector<OnnxNode> nodes;
  std::map<std::string, OnnxTensor> initializers;

  //! The initializer called `name`, or nullptr.
  const OnnxTensor* Initializer(const std::string& name) const;
};

//! Parses a serialized ModelProto. DataLoss when the bytes are not a
//! well-formed protobuf message, or an initializer's data does not match its
//! dims and type (what to do: check that the file is a complete .onnx model).
StatusOr<OnnxGraph> ParseOnnxModel(std::span<const uint8_t> bytes);

}  // namespace kenning::vision

#endif  // KENNING_VISION_ONNX_GRAPH_H_
