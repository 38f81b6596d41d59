#include "vision/onnx_embedder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "base/sha256.h"
#include "vision/image_decoder.h"
#include "vision/image_resize.h"

namespace kenning::vision {

OnnxEmbedder::OnnxEmbedder(OnnxEmbedderConfig config, std::vector<uchar> model_bytes)
    : config_(std::move(config)), model_bytes_(std::move(model_bytes)) {}

OnnxEmbedder::~OnnxEmbedder() = default;

StatusOr<std::unique_ptr<OnnxEmbedder>> OnnxEmbedder::Create(OnnxEmbedderConfig config) {
  // One forward pass runs on its caller's thread alone; concurrency comes from
  // the callers (requests, reference builds), one net each. OpenCV's own pool
  // would split each pass over the cores: measured over HTTP on 2 cores, one
  // robot at a time, that took 42 ms of CPU a request against 23 ms for the
  // same median latency (21 ms), so the second core was lost to the next
  // request (docs/benchmarks.md, "The JPEG path").
  cv::setNumThreads(1);
  std::ifstream in(config.model_path, std::ios::binary);
  if (!in) return NotFoundError("cannot open ONNX model " + config.model_path.string());
  std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) return DataLossError("ONNX model " + config.model_path.string() + " is empty");
  Sha256 hasher;
  hasher.Update(bytes.data(), bytes.size());
  std::string model_hash = HexEncode(hasher.Final());
  std::unique_ptr<OnnxEmbedder> e(new OnnxEmbedder(std::move(config), std::move(bytes)));
  e->version_ = e->config_.name + "/onnx:" + model_hash.substr(0, 12) +
                "/cfg:" + Sha256Hex(e->config_.Canonical()).substr(0, 8);
  KENNING_ASSIGN_OR_RETURN(e->quantized_, e->CompileQuantized());
  if (e->quantized_) e->version_ += "/xnnpack";

  // Probe: a mid-grey image through the runtime Embed uses checks the layers,
  // the output types and the embedding length once, at load time. With
  // XNNPACK no OpenCV net is built until EmbedWithLogits asks for one (it
  // would hold tens of MB for nothing), so a wrong logits_layer shows there.
  e->dim_ = -1;
  cv::Mat grey(e->config_.input_height, e->config_.input_width, CV_8UC3, cv::Scalar(128, 128, 128));
  if (e->quantized_) {
    StatusOr<search::Vector> probe = e->RunQuantized(grey);
    if (!probe.ok())
      return probe.status().WithContext("checking " + e->config_.model_path.string());
    e->dim_ = static_cast<int>(probe->size());
  } else {
    StatusOr<Outputs> probe = e->Run(grey, !e->config_.logits_layer.empty());
    if (!probe.ok())
      return probe.status().WithContext("checking " + e->config_.model_path.string());
    e->dim_ = static_cast<int>(probe->embedding.size());
  }
  if (e->config_.dim != 0 && e->config_.dim != e->dim_) {
    return InvalidArgumentError("layer '" + e->config_.embedding_layer + "' gives " +
                                std::to_string(e->dim_) + " values but the config says dim " +
                                std::to_string(e->config_.dim));
  }
  return e;
}

StatusOr<cv::Mat> OnnxEmbedder::Preprocess(const cv::Mat& image) const {
  KENNING_ASSIGN_OR_RETURN(cv::Mat bgr, AsBgr8(image));
  cv::Mat crop = ResizeAndCenterCrop(bgr, cv::Size(config_.input_width, config_.input_height));
  cv::Mat ordered;
  if (config_.rgb) {
    cv::cvtColor(crop, ordered, cv::COLOR_BGR2RGB);
  } else {
    ordered = crop;
  }
  cv::Mat f;
  ordered.convertTo(f, CV_32FC3, config_.scale);
  const auto& m = config_.mean;
  const auto& s = config_.std;
  cv::subtract(f, cv::Scalar(m[0], m[1], m[2]), f);
  cv::divide(f, cv::Scalar(s[0], s[1], s[2]), f);
  return cv::dnn::blobFromImage(f);  // NCHW, no further scaling
}

StatusOr<bool> OnnxEmbedder::CompileQuantized() {
  using Runtime = OnnxEmbedderConfig::Runtime;
  if (config_.runtime == Runtime::kOpenCv) return false;
  StatusOr<std::unique_ptr<QuantizedNet>> net = AcquireQuantized();
  if (net.ok() && !config_.dequantize) {
    net = InvalidArgumentError("the embedding layer is int8 but the config has no 'dequantize'");
  }
  if (!net.ok()) {
    if (config_.runtime == Runtime::kAuto) return false;  // OpenCV DNN runs what XNNPACK cannot
    return net.status().WithContext("runtime xnnpack for " + config_.model_path.string());
  }
  ReleaseQuantized(std::move(*net));
  return true;
}

StatusOr<std::unique_ptr<QuantizedNet>> OnnxEmbedder::AcquireQuantized() const {
  {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (!idle_quantized_.empty()) {
      std::unique_ptr<QuantizedNet> net = std::move(idle_quantized_.back());
      idle_quantized_.pop_back();
      return net;
    }
  }
  // Parsed again for every new net: the pool grows to the number of callers
  // at once, and the parsed values are larger than the packed weights.
  KENNING_ASSIGN_OR_RETURN(OnnxGraph graph, ParseOnnxModel(std::span<const uint8_t>(model_bytes_)));
  return QuantizedNet::Compile(graph, config_.embedding_layer, config_.input_width,
                               config_.input_height);
}

void OnnxEmbedder::ReleaseQuantized(std::unique_ptr<QuantizedNet> net) const {
  std::lock_guard<std::mutex> lock(pool_mutex_);
  idle_quantized_.push_back(std::move(net));
}

StatusOr<search::Vector> OnnxEmbedder::RunQuantized(const cv::Mat& image) const {
  // A greyscale image stays one channel through the resize: each of the
  // three equal channels would resize to the same values, so the crop's one
  // channel stands for all three (a third of the resize's work).
  KENNING_ASSIGN_OR_RETURN(cv::Mat pixels, AsGreyOrBgr8(image));
  cv::Mat crop = ResizeAndCenterCrop(pixels, cv::Size(config_.input_width, config_.input_height));
  KENNING_ASSIGN_OR_RETURN(std::unique_ptr<QuantizedNet> net, AcquireQuantized());
  // Preprocess's float steps in its order (x · scale − mean) / std, each in
  // float as OpenCV computes them, then the network's quantisation: the
  // network's int8 input value of each channel is a function of the pixel's
  // 8-bit value alone, worked out once for all 256 (the same numbers as
  // those steps over every pixel, in one table lookup a value).
  std::array<std::array<int8_t, 256>, 3> table;
  const float pixel_scale = static_cast<float>(config_.scale), in_scale = net->input_scale();
  const int in_zero = net->input_zero_point();
  for (int c = 0; c < 3; ++c) {
    const float mean = static_cast<float>(config_.mean[c]), sd = static_cast<float>(config_.std[c]);
    for (int x = 0; x < 256; ++x) {
      const float v = (static_cast<float>(x) * pixel_scale - mean) / sd;
      table[c][x] = QuantizedNet::Quantize(v, in_scale, in_zero);
    }
  }
  // The network's channel c reads the pixel's channel from[c] (BGR pixels;
  // channel 0 for all three of a grey pixel).
  const int step = crop.channels();
  const std::array<int, 3> from = step == 1     ? std::array<int, 3>{0, 0, 0}
                                  : config_.rgb ? std::array<int, 3>{2, 1, 0}
                                                : std::array<int, 3>{0, 1, 2};
  int8_t* dst = net->input().data();
  for (int y = 0; y < crop.rows; ++y) {
    const uint8_t* px = crop.ptr<uint8_t>(y);
    for (int x = 0; x < crop.cols; ++x, px += step, dst += 3) {
      dst[0] = table[0][px[from[0]]];
      dst[1] = table[1][px[from[1]]];
      dst[2] = table[2][px[from[2]]];
    }
  }
  StatusOr<std::span<const int8_t>> out = net->RunOnInput();
  if (!out.ok()) return out.status();  // a failed run leaves the net in an unknown state: drop it
  search::Vector v(static_cast<Eigen::Index>(out->size()));
  const double offset = config_.dequantize->offset, scale = config_.dequantize->scale;
  for (size_t i = 0; i < out->size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = static_cast<float>(((*out)[i] + offset) * scale);
  }
  ReleaseQuantized(std::move(net));
  return v;
}

StatusOr<std::unique_ptr<cv::dnn::Net>> OnnxEmbedder::AcquireNet() const {
  {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (!idle_nets_.empty()) {
      std::unique_ptr<cv::dnn::Net> net = std::move(idle_nets_.back());
      idle_nets_.pop_back();
      return net;
    }
  }
  try {
    auto net = std::make_unique<cv::dnn::Net>(cv::dnn::readNetFromONNX(
        reinterpret_cast<const char*>(model_bytes_.data()), model_bytes_.size()));
    net->setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net->setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    return net;
  } catch (const cv::Exception& e) {
    return DataLossError("OpenCV DNN cannot read ONNX model " + config_.model_path.string() + ": " +
                         e.what());
  }
}

void OnnxEmbedder::ReleaseNet(std::unique_ptr<cv::dnn::Net> net) const {
  std::lock_guard<std::mutex> lock(pool_mutex_);
  idle_nets_.push_back(std::move(net));
}

StatusOr<search::Vector> OnnxEmbedder::ToVector(const cv::Mat& out, bool dequantize) const {
  const int n = static_cast<int>(out.total());
  search::Vector v(n);
  if (out.depth() == CV_8S && dequantize && config_.dequantize) {
    const auto* p = out.ptr<int8_t>();
    const double offset = config_.dequantize->offset, scale = config_.dequantize->scale;
    for (int i = 0; i < n; ++i) v[i] = static_cast<float>((p[i] + offset) * scale);
    return v;
  }
  if (out.depth() == CV_32F && !(dequantize && config_.dequantize)) {
    const auto* p = out.ptr<float>();
    for (int i = 0; i < n; ++i) v[i] = p[i];
    return v;
  }
  return InvalidArgumentError(
      std::string("layer output has OpenCV depth ") + std::to_string(out.depth()) +
      (config_.dequantize ? " but 'dequantize' expects int8 (depth 1)"
                          : "; an int8 output (depth 1) needs 'dequantize' in the config"));
}

StatusOr<OnnxEmbedder::Outputs> OnnxEmbedder::Run(const cv::Mat& bgr, bool with_logits) const {
  KENNING_ASSIGN_OR_RETURN(cv::Mat blob, Preprocess(bgr));
  KENNING_ASSIGN_OR_RETURN(std::unique_ptr<cv::dnn::Net> net, AcquireNet());
  std::vector<cv::String> layers = {config_.embedding_layer};
  if (with_logits) layers.push_back(config_.logits_layer);
  std::vector<cv::Mat> outs;
  try {
    net->setInput(blob);
    net->forward(outs, layers);
  } catch (const cv::Exception& e) {
    // A failed forward leaves the net in an unknown state: drop it.
    return InvalidArgumentError("forward pass to layer(s) '" + config_.embedding_layer +
                                (with_logits ? "', '" + config_.logits_layer : std::string()) +
                                "' failed (check the layer names): " + e.what());
  }
  ReleaseNet(std::move(net));
  Outputs result;
  KENNING_ASSIGN_OR_RETURN(result.embedding, ToVector(outs[0], /*dequantize=*/true));
  if (dim_ > 0 && result.embedding.size() != dim_) {
    return InternalError("embedding length changed from " + std::to_string(dim_) + " to " +
                         std::to_string(result.embedding.size()));
  }
  if (with_logits) {
    KENNING_ASSIGN_OR_RETURN(result.logits, ToVector(outs[1], false));
  }
  return result;
}

StatusOr<search::Vector> OnnxEmbedder::Embed(const cv::Mat& bgr) const {
  if (quantized_) return RunQuantized(bgr);
  KENNING_ASSIGN_OR_RETURN(Outputs out, Run(bgr, false));
  return std::move(out.embedding);
}

StatusOr<OnnxEmbedder::Outputs> OnnxEmbedder::EmbedWithLogits(const cv::Mat& bgr) const {
  if (config_.logits_layer.empty()) {
    return FailedPreconditionError("embedder '" + config_.name + "' has no logits_layer");
  }
  return Run(bgr, true);
}

}  // namespace kenning::vision
