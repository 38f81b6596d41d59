#include "vision/quantized_net.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>

#include <xnnpack.h>

namespace kenning::vision {
namespace {

constexpr int32_t kUint8 = 2;

//! A tensor while compiling: NHWC shape, quantisation, and its buffer.
struct Tensor {
  int h = 0, w = 0, c = 0;
  float scale = 1;
  int zero_point = 0;  // of the int8 form
  std::vector<int8_t>* data = nullptr;
};

//! The graph uses something this compiler does not map.
Status Unsupported(std::string what) {
  return FailedPreconditionError("int8 compiler: " + what +
                                 " is not supported; run the model with runtime \"opencv\"");
}

Status XnnStatus(xnn_status s, const std::string& what) {
  if (s == xnn_status_success) return Status::Ok();
  return InternalError("XNNPACK " + what + " failed with status " + std::to_string(s));
}

Status InitializeXnnpack() {
  static std::once_flag once;
  static xnn_status status = xnn_status_uninitialized;
  std::call_once(once, [] { status = xnn_initialize(nullptr); });
  if (status == xnn_status_unsupported_hardware) {
    return FailedPreconditionError("XNNPACK does not support this CPU");
  }
  return XnnStatus(status, "initialisation");
}

//! Compiles one graph; owns nothing (the net does).
class Compiler {
 public:
  explicit Compiler(const OnnxGraph& graph) : graph_(graph) {}

  StatusOr<const OnnxTensor*> Init(const OnnxNode& n, size_t input) const {
    if (input >= n.inputs.size()) {
      return Unsupported(n.op_type + " node '" + n.name + "' lacks input " + std::to_string(input));
    }
    const OnnxTensor* t = graph_.Initializer(n.inputs[input]);
    if (t == nullptr || t->values.empty()) {
      return Unsupported(n.op_type + " node '" + n.name + "': input '" + n.inputs[input] +
                         "' is not a constant");
    }
    return t;
  }

  //! Scale and zero point (int8 form) from two scalar inputs.
  Status Quantisation(const OnnxNode& n, size_t scale_input, float* scale, int* zero_point) const {
    KENNING_ASSIGN_OR_RETURN(const OnnxTensor* s, Init(n, scale_input));
    KENNING_ASSIGN_OR_RETURN(const OnnxTensor* z, Init(n, scale_input + 1));
    if (s->values.size() != 1 || z->values.size() != 1) {
      return Unsupported(n.op_type + " node '" + n.name + "': per-channel activation quantisation");
    }
    *scale = static_cast<float>(s->values[0]);
    *zero_point = static_cast<int>(z->values[0]) - (z->data_type == kUint8 ? 128 : 0);
    return Status::Ok();
  }

  StatusOr<Tensor> Input(const OnnxNode& n, size_t input) const {
    auto it = tensors_.find(input < n.inputs.size() ? n.inputs[input] : std::string());
    if (it == tensors_.end()) {
      return Unsupported(n.op_type + " node '" + n.name + "' reads a tensor no compiled " +
                         "operator produces");
    }
    return it->second;
  }

  std::map<std::string, Tensor> tensors_;

 private:
  const OnnxGraph& graph_;
};

}  // namespace

struct QuantizedNet::Operator {
  xnn_operator_t op = nullptr;
  std::string name;
};

QuantizedNet::~QuantizedNet() {
  for (Operator& o : operators_) xnn_delete_operator(o.op);
}

StatusOr<std::unique_ptr<QuantizedNet>> QuantizedNet::Compile(const OnnxGraph& graph,
                                                              const std::string& output_node,
                                                              int width, int height) {
  KENNING_RETURN_IF_ERROR(InitializeXnnpack());
  std::unique_ptr<QuantizedNet> net(new QuantizedNet());
  net->width_ = width;
  net->height_ = height;
  Compiler c(graph);
  auto buffer = [&](const Tensor& t) {
    net->buffers_.push_back(std::make_unique<std::vector<int8_t>>(
        static_cast<size_t>(t.h) * static_cast<size_t>(t.w) * static_cast<size_t>(t.c)));
    return net->buffers_.back().get();
  };
  auto keep = [&](xnn_operator_t op, const OnnxNode& n) {
    net->operators_.push_back(Operator{op, n.name});
  };
  const std::string prefix = "onnx_node!";
  std::string wanted =
      output_node.rfind(prefix, 0) == 0 ? output_node.substr(prefix.size()) : output_node;
  for (const OnnxNode& n : graph.nodes) {
    const bool last = n.name == wanted || (!n.outputs.empty() && n.outputs[0] == wanted);
    if (n.outputs.empty()) continue;
    Tensor y;
    if (n.op_type == "QuantizeLinear") {
      y.h = height;
      y.w = width;
      y.c = 3;
      KENNING_RETURN_IF_ERROR(c.Quantisation(n, 1, &y.scale, &y.zero_point));
      if (net->input_.empty()) {
        net->input_scale_ = y.scale;
        net->input_zero_point_ = y.zero_point;
        net->input_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 3);
        y.data = &net->input_;
      } else {
        return Unsupported("a second QuantizeLinear node ('" + n.name + "')");
      }
    } else if (n.op_type == "QLinearConv") {
      KENNING_ASSIGN_OR_RETURN(Tensor x, c.Input(n, 0));
      float x_scale = 0;
      int x_zp = 0;
      KENNING_RETURN_IF_ERROR(c.Quantisation(n, 1, &x_scale, &x_zp));
      KENNING_RETURN_IF_ERROR(c.Quantisation(n, 6, &y.scale, &y.zero_point));
      KENNING_ASSIGN_OR_RETURN(const OnnxTensor* w, c.Init(n, 3));
      KENNING_ASSIGN_OR_RETURN(const OnnxTensor* ws, c.Init(n, 4));
      KENNING_ASSIGN_OR_RETURN(const OnnxTensor* wz, c.Init(n, 5));
      if (w->dims.size() != 4) return Unsupported("QLinearConv '" + n.name + "': not 2-D");
      const int64_t groups = n.Int("group", 1);
      const int64_t cout = w->dims[0], gic = w->dims[1], kh = w->dims[2], kw = w->dims[3];
      if (groups <= 0 || cout % groups != 0 || gic * groups != x.c) {
        return Unsupported("QLinearConv '" + n.name + "': channels do not match groups");
      }
      const int64_t goc = cout / groups;
      if (std::any_of(wz->values.begin(), wz->values.end(), [](double v) { return v != 0; })) {
        return Unsupported("QLinearConv '" + n.name + "': weight zero point not 0");
      }
      std::vector<float> kernel_scale(static_cast<size_t>(cout));
      for (int64_t o = 0; o < cout; ++o) {
        kernel_scale[o] =
            static_cast<float>(ws->values.size() == 1 ? ws->values[0] : ws->values[o]);
      }
      if (ws->values.size() != 1 && static_cast<int64_t>(ws->values.size()) != cout) {
        return Unsupported("QLinearConv '" + n.name +
                           "': weight scales per neither tensor nor channel");
      }
      // ONNX [Cout][Cin/g][kh][kw] → XNNPACK [g][Cout/g][kh][kw][Cin/g].
      std::vector<int8_t> kernel(static_cast<size_t>(w->Count()));
      for (int64_t o = 0; o < cout; ++o) {
        for (int64_t i = 0; i < gic; ++i) {
          for (int64_t yy = 0; yy < kh; ++yy) {
            for (int64_t xx = 0; xx < kw; ++xx) {
              kernel[((o * kh + yy) * kw + xx) * gic + i] =
                  static_cast<int8_t>(w->values[((o * gic + i) * kh + yy) * kw + xx]);
            }
          }
        }
      }
      std::vector<int32_t> bias(static_cast<size_t>(cout), 0);
      if (n.inputs.size() > 8 && !n.inputs[8].empty()) {
        KENNING_ASSIGN_OR_RETURN(const OnnxTensor* b, c.Init(n, 8));
        if (b->Count() != cout) return Unsupported("QLinearConv '" + n.name + "': bias length");
        for (int64_t o = 0; o < cout; ++o) bias[o] = static_cast<int32_t>(b->values[o]);
      }
      std::vector<int64_t> pads = n.Ints("pads", {0, 0, 0, 0});
      std::vector<int64_t> strides = n.Ints("strides", {1, 1});
      std::vector<int64_t> dilations = n.Ints("dilations", {1, 1});
      if (pads.size() != 4 || strides.size() != 2 || dilations.size() != 2) {
        return Unsupported("QLinearConv '" + n.name + "': pads, strides or dilations");
      }
      xnn_operator_t op = nullptr;
      KENNING_RETURN_IF_ERROR(XnnStatus(
          xnn_create_convolution2d_nhwc_qc8(
              static_cast<uint32_t>(pads[0]), static_cast<uint32_t>(pads[3]),
              static_cast<uint32_t>(pads[2]), static_cast<uint32_t>(pads[1]),
              static_cast<uint32_t>(kh), static_cast<uint32_t>(kw),
              static_cast<uint32_t>(strides[0]), static_cast<uint32_t>(strides[1]),
              static_cast<uint32_t>(dilations[0]), static_cast<uint32_t>(dilations[1]),
              static_cast<uint32_t>(groups), static_cast<size_t>(gic), static_cast<size_t>(goc),
              static_cast<size_t>(x.c), static_cast<size_t>(cout), static_cast<int8_t>(x_zp),
              x_scale, kernel_scale.data(), kernel.data(), bias.data(),
              static_cast<int8_t>(y.zero_point), y.scale, -128, 127, 0, &op),
          "convolution '" + n.name + "'"));
      keep(op, n);
      y.c = static_cast<int>(cout);
      y.h = static_cast<int>((x.h + pads[0] + pads[2] - dilations[0] * (kh - 1) - 1) / strides[0] +
                             1);
      y.w = static_cast<int>((x.w + pads[1] + pads[3] - dilations[1] * (kw - 1) - 1) / strides[1] +
                             1);
      y.data = buffer(y);
      KENNING_RETURN_IF_ERROR(
          XnnStatus(xnn_setup_convolution2d_nhwc_qc8(op, 1, static_cast<size_t>(x.h),
                                                     static_cast<size_t>(x.w), x.data->data(),
                                                     y.data->data(), nullptr),
                    "convolution '" + n.name + "' setup"));
    } else if (n.op_type == "QLinearAdd") {
      KENNING_ASSIGN_OR_RETURN(Tensor a, c.Input(n, 0));
      KENNING_ASSIGN_OR_RETURN(Tensor b, c.Input(n, 3));
      if (a.h != b.h || a.w != b.w || a.c != b.c) {
        return Unsupported("QLinearAdd '" + n.name + "': broadcasting");
      }
      float a_scale = 0, b_scale = 0;
      int a_zp = 0, b_zp = 0;
      KENNING_RETURN_IF_ERROR(c.Quantisation(n, 1, &a_scale, &a_zp));
      KENNING_RETURN_IF_ERROR(c.Quantisation(n, 4, &b_scale, &b_zp));
      KENNING_RETURN_IF_ERROR(c.Quantisation(n, 6, &y.scale, &y.zero_point));
      xnn_operator_t op = nullptr;
      KENNING_RETURN_IF_ERROR(XnnStatus(
          xnn_create_add_nd_qs8(static_cast<int8_t>(a_zp), a_scale, static_cast<int8_t>(b_zp),
                                b_scale, static_cast<int8_t>(y.zero_point), y.scale, -128, 127, 0,
                                &op),
          "addition '" + n.name + "'"));
      keep(op, n);
      y.h = a.h;
      y.w = a.w;
      y.c = a.c;
      y.data = buffer(y);
      const std::array<size_t, 4> shape = {1, static_cast<size_t>(a.h), static_cast<size_t>(a.w),
                                           static_cast<size_t>(a.c)};
      KENNING_RETURN_IF_ERROR(
          XnnStatus(xnn_setup_add_nd_qs8(op, 4, shape.data(), 4, shape.data(), a.data->data(),
                                         b.data->data(), y.data->data(), nullptr),
                    "addition '" + n.name + "' setup"));
    } else if (n.op_type == "QLinearGlobalAveragePool") {
      KENNING_ASSIGN_OR_RETURN(Tensor x, c.Input(n, 0));
      float x_scale = 0;
      int x_zp = 0;
      KENNING_RETURN_IF_ERROR(c.Quantisation(n, 1, &x_scale, &x_zp));
      KENNING_RETURN_IF_ERROR(c.Quantisation(n, 3, &y.scale, &y.zero_point));
      xnn_operator_t op = nullptr;
      KENNING_RETURN_IF_ERROR(
          XnnStatus(xnn_create_global_average_pooling_nwc_qs8(
                        static_cast<size_t>(x.c), static_cast<size_t>(x.c),
                        static_cast<size_t>(x.c), static_cast<int8_t>(x_zp), x_scale,
                        static_cast<int8_t>(y.zero_point), y.scale, -128, 127, 0, &op),
                    "average pooling '" + n.name + "'"));
      keep(op, n);
      y.h = 1;
      y.w = 1;
      y.c = x.c;
      y.data = buffer(y);
      KENNING_RETURN_IF_ERROR(XnnStatus(
          xnn_setup_global_average_pooling_nwc_qs8(op, 1, static_cast<size_t>(x.h * x.w),
                                                   x.data->data(), y.data->data(), nullptr),
          "average pooling '" + n.name + "' setup"));
    } else if (n.op_type == "Reshape") {
      // A flatten of a 1 × C × 1 × 1 tensor: the same C values in NHWC.
      KENNING_ASSIGN_OR_RETURN(Tensor x, c.Input(n, 0));
      if (x.h != 1 || x.w != 1) {
        return Unsupported("Reshape '" + n.name + "' of a tensor with spatial extent");
      }
      y = x;
    } else if (!last &&
               (n.op_type == "Shape" || n.op_type == "Gather" || n.op_type == "Unsqueeze" ||
                n.op_type == "Concat" || n.op_type == "DequantizeLinear")) {
      // Shape arithmetic for a Reshape, whose target the compiler derives
      // itself. Skipped nodes produce no tensor: an operator reading one fails.
      continue;
    } else {
      return Unsupported("operator " + n.op_type + " (node '" + n.name + "') before the output '" +
                         output_node + "'");
    }
    c.tensors_[n.outputs[0]] = y;
    if (last) {
      net->output_ = y.data;
      net->output_scale_ = y.scale;
      net->output_zero_point_ = y.zero_point;
      return net;
    }
  }
  return InvalidArgumentError("the model has no node '" + wanted + "'");
}

StatusOr<std::span<const int8_t>> QuantizedNet::Run(std::span<const float> nchw) {
  const size_t plane = static_cast<size_t>(width_) * static_cast<size_t>(height_);
  if (nchw.size() != 3 * plane) {
    return InvalidArgumentError("network input of " + std::to_string(nchw.size()) +
                                " values; expected " + std::to_string(3 * plane));
  }
  // QuantizeLinear: round half to even (the default rounding mode), saturate.
  for (size_t ch = 0; ch < 3; ++ch) {
    const float* src = nchw.data() + ch * plane;
    int8_t* dst = input_.data() + ch;
    for (size_t i = 0; i < plane; ++i) {
      const float q = std::nearbyint(src[i] / input_scale_) + static_cast<float>(input_zero_point_);
      dst[i * 3] = static_cast<int8_t>(std::clamp(q, -128.0f, 127.0f));
    }
  }
  for (const Operator& o : operators_) {
    KENNING_RETURN_IF_ERROR(XnnStatus(xnn_run_operator(o.op, nullptr), "running '" + o.name + "'"));
  }
  return std::span<const int8_t>(*output_);
}

}  // namespace kenning::vision
