#include "vision/quantized_net.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>

#include <xnnpack.h>

namespace kenning::vision {
namespace {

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

// Nodes that only compute a Reshape's target shape, which the compiler
// derives itself. Skipped nodes produce no tensor: an operator reading one
// fails to compile.
bool ShapeArithmetic(const std::string& op) {
  return op == "Shape" || op == "Gather" || op == "Unsqueeze" || op == "Concat" ||
         op == "DequantizeLinear";
}

}  // namespace

struct QuantizedNet::Operator {
  xnn_operator_t op = nullptr;
  std::string name;
};

//! Maps one node at a time onto XNNPACK operators owned by the net, each
//! set up once on the buffers it reads and writes.
class QuantizedNetCompiler {
 public:
  QuantizedNetCompiler(const OnnxGraph& graph, QuantizedNet* net) : graph_(graph), net_(net) {}

  //! The node's output tensor, its operators added to the net.
  StatusOr<Tensor> Node(const OnnxNode& n) {
    if (n.op_type == "QuantizeLinear") return Quantize(n);
    if (n.op_type == "QLinearConv") return Convolution(n);
    if (n.op_type == "QLinearAdd") return Addition(n);
    if (n.op_type == "QLinearGlobalAveragePool") return AveragePool(n);
    if (n.op_type == "Reshape") return Flatten(n);
    return Unsupported("operator " + n.op_type + " (node '" + n.name + "')");
  }

  void Produced(const std::string& name, const Tensor& t) { tensors_[name] = t; }

 private:
  StatusOr<const OnnxTensor*> Init(const OnnxNode& n, size_t input) const {
    const OnnxTensor* t = input < n.inputs.size() ? graph_.Initializer(n.inputs[input]) : nullptr;
    if (t == nullptr || t->values.empty()) {
      return Unsupported(n.op_type + " node '" + n.name + "' with input " + std::to_string(input) +
                         " not a constant");
    }
    return t;
  }

  //! Scale and zero point (int8 form) from the scalar inputs `at` and `at` + 1.
  Status Quantisation(const OnnxNode& n, size_t at, float* scale, int* zero_point) const {
    KENNING_ASSIGN_OR_RETURN(const OnnxTensor* s, Init(n, at));
    KENNING_ASSIGN_OR_RETURN(const OnnxTensor* z, Init(n, at + 1));
    if (s->values.size() != 1 || z->values.size() != 1) {
      return Unsupported(n.op_type + " node '" + n.name + "': per-channel activation quantisation");
    }
    const double zp = z->values[0] - (z->data_type == OnnxTensor::kUint8 ? 128 : 0);
    if (!(s->values[0] > 0 && s->values[0] < 1e30) || !(zp >= -128 && zp <= 127)) {
      return Unsupported(n.op_type + " node '" + n.name + "': a scale or zero point out of range");
    }
    *scale = static_cast<float>(s->values[0]);
    *zero_point = static_cast<int>(zp);
    return Status::Ok();
  }

  //! A tensor an earlier operator produced, with the quantisation the node
  //! declares for it at inputs `at` and `at` + 1.
  StatusOr<Tensor> Input(const OnnxNode& n, size_t input, size_t at) const {
    auto it = tensors_.find(input < n.inputs.size() ? n.inputs[input] : std::string());
    if (it == tensors_.end()) {
      return Unsupported(n.op_type + " node '" + n.name +
                         "' reading a tensor no compiled operator produces");
    }
    Tensor t = it->second;
    KENNING_RETURN_IF_ERROR(Quantisation(n, at, &t.scale, &t.zero_point));
    return t;
  }

  //! An output tensor of the given shape, quantised as inputs `at`, `at` + 1 say.
  StatusOr<Tensor> Output(const OnnxNode& n, size_t at, int h, int w, int c) {
    Tensor y{h, w, c, 1, 0, nullptr};
    KENNING_RETURN_IF_ERROR(Quantisation(n, at, &y.scale, &y.zero_point));
    net_->buffers_.push_back(std::make_unique<std::vector<int8_t>>(
        static_cast<size_t>(h) * static_cast<size_t>(w) * static_cast<size_t>(c) +
        XNN_EXTRA_BYTES));
    y.data = net_->buffers_.back().get();
    return y;
  }

  //! Takes `*op` once its create call (`created`) has returned.
  Status Keep(xnn_status created, const xnn_operator_t* op, const OnnxNode& n) {
    if (created == xnn_status_invalid_parameter || created == xnn_status_unsupported_parameter) {
      // e.g. a ratio of scales outside what its int8 requantisation can represent
      return Unsupported(n.op_type + " node '" + n.name + "' with parameters XNNPACK refuses");
    }
    KENNING_RETURN_IF_ERROR(XnnStatus(created, n.op_type + " '" + n.name + "'"));
    net_->operators_.push_back(QuantizedNet::Operator{*op, n.name});
    return Status::Ok();
  }

  StatusOr<Tensor> Quantize(const OnnxNode& n) {
    if (!net_->input_.empty())
      return Unsupported("a second QuantizeLinear node ('" + n.name + "')");
    Tensor y{net_->height_, net_->width_, 3, 1, 0, &net_->input_};
    KENNING_RETURN_IF_ERROR(Quantisation(n, 1, &y.scale, &y.zero_point));
    net_->input_scale_ = y.scale;
    net_->input_zero_point_ = y.zero_point;
    net_->input_size_ = static_cast<size_t>(y.h) * static_cast<size_t>(y.w) * 3;
    net_->input_.resize(net_->input_size_ + XNN_EXTRA_BYTES);
    return y;
  }

  StatusOr<Tensor> Convolution(const OnnxNode& n) {
    KENNING_ASSIGN_OR_RETURN(Tensor x, Input(n, 0, 1));
    KENNING_ASSIGN_OR_RETURN(const OnnxTensor* w, Init(n, 3));
    KENNING_ASSIGN_OR_RETURN(const OnnxTensor* ws, Init(n, 4));
    KENNING_ASSIGN_OR_RETURN(const OnnxTensor* wz, Init(n, 5));
    const std::string what = "QLinearConv '" + n.name + "'";
    if (w->dims.size() != 4) return Unsupported(what + ": not 2-D");
    if (w->data_type != OnnxTensor::kInt8) return Unsupported(what + ": weights that are not int8");
    if (std::any_of(ws->values.begin(), ws->values.end(),
                    [](double v) { return !(v > 0 && v < 1e30); })) {
      return Unsupported(what + ": a weight scale out of range");
    }
    const int64_t groups = n.Int("group", 1);
    const int64_t cout = w->dims[0], gic = w->dims[1], kh = w->dims[2], kw = w->dims[3];
    if (groups <= 0 || cout % groups != 0 || gic * groups != x.c) {
      return Unsupported(what + ": channels that do not match the groups");
    }
    if (std::any_of(wz->values.begin(), wz->values.end(), [](double v) { return v != 0; })) {
      return Unsupported(what + ": a weight zero point other than 0");
    }
    if (ws->values.size() != 1 && static_cast<int64_t>(ws->values.size()) != cout) {
      return Unsupported(what + ": weight scales neither per tensor nor per channel");
    }
    std::vector<float> kernel_scale(static_cast<size_t>(cout));
    for (int64_t o = 0; o < cout; ++o) {
      kernel_scale[o] = static_cast<float>(ws->values[ws->values.size() == 1 ? 0 : o]);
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
      KENNING_ASSIGN_OR_RETURN(const OnnxTensor* b, Init(n, 8));
      if (b->Count() != cout) return Unsupported(what + ": a bias of another length");
      if (b->data_type != OnnxTensor::kInt32)
        return Unsupported(what + ": a bias that is not int32");
      for (int64_t o = 0; o < cout; ++o) bias[o] = static_cast<int32_t>(b->values[o]);
    }
    const std::vector<int64_t> pads = n.Ints("pads", {0, 0, 0, 0});  // top, left, bottom, right
    const std::vector<int64_t> strides = n.Ints("strides", {1, 1});
    const std::vector<int64_t> dilations = n.Ints("dilations", {1, 1});
    if (pads.size() != 4 || strides.size() != 2 || dilations.size() != 2) {
      return Unsupported(what + ": pads, strides or dilations not of 2-D");
    }
    if (kh < 1 || kw < 1 || strides[0] < 1 || strides[1] < 1 || dilations[0] < 1 ||
        dilations[1] < 1 || std::any_of(pads.begin(), pads.end(), [&](int64_t p) {
          return p < 0 || p >= std::max(dilations[0] * (kh - 1), dilations[1] * (kw - 1)) + 1;
        })) {
      return Unsupported(what + ": a kernel, stride, dilation or padding out of range");
    }
    const int oh =
        static_cast<int>((x.h + pads[0] + pads[2] - dilations[0] * (kh - 1) - 1) / strides[0] + 1);
    const int ow =
        static_cast<int>((x.w + pads[1] + pads[3] - dilations[1] * (kw - 1) - 1) / strides[1] + 1);
    if (oh < 1 || ow < 1) return Unsupported(what + ": a kernel larger than its input");
    KENNING_ASSIGN_OR_RETURN(Tensor y, Output(n, 6, oh, ow, static_cast<int>(cout)));
    auto u32 = [](int64_t v) { return static_cast<uint32_t>(v); };
    xnn_operator_t op = nullptr;
    KENNING_RETURN_IF_ERROR(
        Keep(xnn_create_convolution2d_nhwc_qc8(
                 u32(pads[0]), u32(pads[3]), u32(pads[2]), u32(pads[1]), u32(kh), u32(kw),
                 u32(strides[0]), u32(strides[1]), u32(dilations[0]), u32(dilations[1]),
                 u32(groups), static_cast<size_t>(gic), static_cast<size_t>(cout / groups),
                 static_cast<size_t>(x.c), static_cast<size_t>(cout),
                 static_cast<int8_t>(x.zero_point), x.scale, kernel_scale.data(), kernel.data(),
                 bias.data(), static_cast<int8_t>(y.zero_point), y.scale, -128, 127, 0, &op),
             &op, n));
    KENNING_RETURN_IF_ERROR(XnnStatus(
        xnn_setup_convolution2d_nhwc_qc8(op, 1, static_cast<size_t>(x.h), static_cast<size_t>(x.w),
                                         x.data->data(), y.data->data(), nullptr),
        what + " setup"));
    return y;
  }

  StatusOr<Tensor> Addition(const OnnxNode& n) {
    KENNING_ASSIGN_OR_RETURN(Tensor a, Input(n, 0, 1));
    KENNING_ASSIGN_OR_RETURN(Tensor b, Input(n, 3, 4));
    if (a.h != b.h || a.w != b.w || a.c != b.c) {
      return Unsupported("QLinearAdd '" + n.name + "': broadcasting");
    }
    KENNING_ASSIGN_OR_RETURN(Tensor y, Output(n, 6, a.h, a.w, a.c));
    xnn_operator_t op = nullptr;
    KENNING_RETURN_IF_ERROR(
        Keep(xnn_create_add_nd_qs8(static_cast<int8_t>(a.zero_point), a.scale,
                                   static_cast<int8_t>(b.zero_point), b.scale,
                                   static_cast<int8_t>(y.zero_point), y.scale, -128, 127, 0, &op),
             &op, n));
    const std::array<size_t, 4> shape = {1, static_cast<size_t>(a.h), static_cast<size_t>(a.w),
                                         static_cast<size_t>(a.c)};
    KENNING_RETURN_IF_ERROR(
        XnnStatus(xnn_setup_add_nd_qs8(op, 4, shape.data(), 4, shape.data(), a.data->data(),
                                       b.data->data(), y.data->data(), nullptr),
                  "QLinearAdd '" + n.name + "' setup"));
    return y;
  }

  StatusOr<Tensor> AveragePool(const OnnxNode& n) {
    KENNING_ASSIGN_OR_RETURN(Tensor x, Input(n, 0, 1));
    KENNING_ASSIGN_OR_RETURN(Tensor y, Output(n, 3, 1, 1, x.c));
    const size_t c = static_cast<size_t>(x.c);
    xnn_operator_t op = nullptr;
    KENNING_RETURN_IF_ERROR(Keep(xnn_create_global_average_pooling_nwc_qs8(
                                     c, c, c, static_cast<int8_t>(x.zero_point), x.scale,
                                     static_cast<int8_t>(y.zero_point), y.scale, -128, 127, 0, &op),
                                 &op, n));
    KENNING_RETURN_IF_ERROR(
        XnnStatus(xnn_setup_global_average_pooling_nwc_qs8(op, 1, static_cast<size_t>(x.h * x.w),
                                                           x.data->data(), y.data->data(), nullptr),
                  "QLinearGlobalAveragePool '" + n.name + "' setup"));
    return y;
  }

  // A flatten of a 1 × C × 1 × 1 tensor: the same C values in NHWC.
  StatusOr<Tensor> Flatten(const OnnxNode& n) const {
    auto it = tensors_.find(n.inputs.empty() ? std::string() : n.inputs[0]);
    if (it == tensors_.end()) return Unsupported("Reshape '" + n.name + "' of an unknown tensor");
    if (it->second.h != 1 || it->second.w != 1) {
      return Unsupported("Reshape '" + n.name + "' of a tensor with spatial extent");
    }
    return it->second;
  }

  const OnnxGraph& graph_;
  QuantizedNet* net_;
  std::map<std::string, Tensor> tensors_;
};

QuantizedNet::~QuantizedNet() {
  for (Operator& o : operators_) xnn_delete_operator(o.op);
}

StatusOr<std::unique_ptr<QuantizedNet>> QuantizedNet::Compile(const OnnxGraph& graph,
                                                              const std::string& output_node,
                                                              int width, int height) {
  if (width < 1 || height < 1 || width > 4096 || height > 4096) {
    return InvalidArgumentError("network input of " + std::to_string(width) + " × " +
                                std::to_string(height) + " pixels; 1 to 4096 a side");
  }
  KENNING_RETURN_IF_ERROR(InitializeXnnpack());
  std::unique_ptr<QuantizedNet> net(new QuantizedNet());
  net->width_ = width;
  net->height_ = height;
  QuantizedNetCompiler compiler(graph, net.get());
  const std::string prefix = "onnx_node!";  // OpenCV DNN's name for a named node
  const std::string wanted =
      output_node.rfind(prefix, 0) == 0 ? output_node.substr(prefix.size()) : output_node;
  for (const OnnxNode& n : graph.nodes) {
    if (n.outputs.empty()) continue;
    const bool last = n.name == wanted || n.outputs[0] == wanted;
    if (!last && ShapeArithmetic(n.op_type)) continue;
    StatusOr<Tensor> y = compiler.Node(n);
    if (!y.ok()) return y.status().WithContext("compiling the model up to '" + output_node + "'");
    compiler.Produced(n.outputs[0], *y);
    if (last) {
      net->output_ = y->data;
      net->output_size_ =
          static_cast<size_t>(y->h) * static_cast<size_t>(y->w) * static_cast<size_t>(y->c);
      net->output_scale_ = y->scale;
      net->output_zero_point_ = y->zero_point;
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
  for (size_t ch = 0; ch < 3; ++ch) {
    const float* src = nchw.data() + ch * plane;
    int8_t* dst = input_.data() + ch;
    for (size_t i = 0; i < plane; ++i)
      dst[i * 3] = Quantize(src[i], input_scale_, input_zero_point_);
  }
  return RunOnInput();
}

StatusOr<std::span<const int8_t>> QuantizedNet::RunOnInput() {
  for (const Operator& o : operators_) {
    KENNING_RETURN_IF_ERROR(XnnStatus(xnn_run_operator(o.op, nullptr), "running '" + o.name + "'"));
  }
  return std::span<const int8_t>(output_->data(), output_size_);
}

}  // namespace kenning::vision
