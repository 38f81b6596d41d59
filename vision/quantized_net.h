#ifndef KENNING_VISION_QUANTIZED_NET_H_
#define KENNING_VISION_QUANTIZED_NET_H_

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "vision/onnx_graph.h"

namespace kenning::vision {

//! An int8 ONNX network in the QLinear form (QuantizeLinear, QLinearConv,
//! QLinearAdd, QLinearGlobalAveragePool, Reshape), compiled into XNNPACK's
//! int8 operators and run up to one tensor.
//!
//! The arithmetic is the model's: every activation is the 8-bit value the
//! QLinear operators define (uint8 tensors are held as int8, value − 128 with
//! zero point − 128, which is the same number), weights keep their per-channel
//! scales, each operator rounds its result to the nearest 8-bit level and
//! saturates. Two runtimes part by a level only where a result lies so close
//! to the middle between two levels that their float arithmetic rounds it
//! apart, and later layers carry that on (docs/benchmarks.md, "The embedder":
//! against OpenCV's DNN and the definitions in double precision, on scene15).
//!
//! Thread-safety: a net owns its buffers; one Run at a time per net.
class QuantizedNet {
 public:
  //! Compiles `graph` for a 1 × 3 × height × width float input, up to the
  //! output of the node named `output_node` (or of the node whose first
  //! output is the tensor `output_node`). FailedPrecondition when the graph
  //! uses an operator or layout this compiler does not map (the caller may run
  //! the model another way) or XNNPACK cannot run on this CPU; InvalidArgument
  //! when no node is called `output_node`.
  static StatusOr<std::unique_ptr<QuantizedNet>> Compile(const OnnxGraph& graph,
                                                         const std::string& output_node, int width,
                                                         int height);

  ~QuantizedNet();
  QuantizedNet(const QuantizedNet&) = delete;
  QuantizedNet& operator=(const QuantizedNet&) = delete;

  //! Runs the net on `nchw` (3 × height × width floats, the network input) and
  //! returns the output tensor's int8 values (uint8 tensors as value − 128).
  StatusOr<std::span<const int8_t>> Run(std::span<const float> nchw);

  //! The input as the first QuantizeLinear makes it: height × width × 3
  //! int8 values (NHWC), q = clamp(round-half-even(x / input_scale()) +
  //! input_zero_point()). A caller that quantises its pixels itself writes
  //! them here and calls RunOnInput.
  std::span<int8_t> input() { return std::span<int8_t>(input_.data(), input_size_); }
  float input_scale() const { return input_scale_; }
  int input_zero_point() const { return input_zero_point_; }
  StatusOr<std::span<const int8_t>> RunOnInput();

  //! One input value quantised as QuantizeLinear does it: x / scale rounded
  //! half to even, plus the zero point, saturated to int8.
  static int8_t Quantize(float x, float scale, int zero_point) {
    // Adding and taking away 1.5 × 2^23 rounds a float below 2^22 in
    // magnitude to an integer in the default rounding mode (to nearest, ties
    // to even), as std::nearbyint does, without a library call per value.
    const float r = std::clamp(x / scale, -1.0e6f, 1.0e6f);
    const float q = (r + 12582912.0f) - 12582912.0f + static_cast<float>(zero_point);
    return static_cast<int8_t>(std::clamp(q, -128.0f, 127.0f));
  }

  //! The output tensor's scale and zero point (the int8 form's): a value v
  //! stands for (v − zero_point) × scale.
  float output_scale() const { return output_scale_; }
  int output_zero_point() const { return output_zero_point_; }

 private:
  friend class QuantizedNetCompiler;
  struct Operator;
  QuantizedNet() = default;

  int width_ = 0, height_ = 0;
  float input_scale_ = 1;
  int input_zero_point_ = 0;
  // Every buffer XNNPACK reads has XNN_EXTRA_BYTES after its tensor: its
  // kernels may read (never write) that far past the end.
  std::vector<int8_t> input_;
  size_t input_size_ = 0;
  std::vector<std::unique_ptr<std::vector<int8_t>>> buffers_;
  std::vector<Operator> operators_;
  const std::vector<int8_t>* output_ = nullptr;
  size_t output_size_ = 0;
  float output_scale_ = 1;
  int output_zero_point_ = 0;
};

}  // namespace kenning::vision

#endif  // KENNING_VISION_QUANTIZED_NET_H_
