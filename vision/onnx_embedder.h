#ifndef KENNING_VISION_ONNX_EMBEDDER_H_
#define KENNING_VISION_ONNX_EMBEDDER_H_

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

#include "vision/onnx_embedder_config.h"
#include "vision/quantized_net.h"
#include "vision/visual_embedder.h"

namespace kenning::vision {

//! A CNN embedder: an ONNX model preprocessed and read out as its
//! OnnxEmbedderConfig says, run by XNNPACK's int8 operators (QuantizedNet) when
//! the model is an int8 QLinear graph that compiles up to the embedding layer,
//! else by OpenCV DNN (cv::dnn). The config's `runtime` can force either.
//!
//! Resize policy: the shorter image side is resized to the network input
//! (INTER_AREA when shrinking, INTER_LINEAR when enlarging), then the centre
//! input_width × input_height is cropped; aspect ratio is kept.
//!
//! Thread-safety: neither a cv::dnn::Net nor a QuantizedNet is thread-safe, so
//! the embedder keeps a pool of nets built from the model bytes held in memory. A call takes an
//! idle net (building one when none is idle) and returns it afterwards: N
//! concurrent callers use N nets, never one net at once. Embed is therefore
//! safe to call from any number of threads on one shared instance.
//! Create turns OpenCV's own thread pool off for the process
//! (cv::setNumThreads(1)): each forward pass runs on its caller's thread.
//!
//! Batches are run one image at a time: OpenCV 4.6's int8 fully-connected
//! layer accepts batch size 1 only.
//!
//! The logits (EmbedWithLogits) always come from OpenCV DNN, whose first net
//! is built on the first call when XNNPACK runs Embed.
class OnnxEmbedder final : public VisualEmbedder {
 public:
  //! The embedding and, when the config names a logits layer, the class scores.
  struct Outputs {
    search::Vector embedding;
    search::Vector logits;  //!< empty without a logits layer
  };

  //! Loads the model, runs one probe forward pass to check the layers and the
  //! dimension. InvalidArgument when a layer is missing or the output type does
  //! not match the dequantize setting, DataLoss when the model cannot be read.
  static StatusOr<std::unique_ptr<OnnxEmbedder>> Create(OnnxEmbedderConfig config);

  ~OnnxEmbedder() override;

  std::string name() const override { return config_.name; }
  int dim() const override { return dim_; }
  //! "<name>/onnx:<first 12 hex of the model sha256>/cfg:<first 8 hex of the
  //! sha256 of config.Canonical()>", e.g. "mobilenetv2/onnx:83530ad8c1e2/cfg:1a2b3c4d",
  //! followed by "/xnnpack" when XNNPACK runs the model.
  std::string version() const override { return version_; }

  StatusOr<search::Vector> Embed(const cv::Mat& bgr) const override;

  //! Embedding plus logits (FailedPrecondition without a logits layer).
  StatusOr<Outputs> EmbedWithLogits(const cv::Mat& bgr) const;

  //! The network input blob (1 × 3 × H × W float) for an image: resize, crop,
  //! channel order, scale, mean, std. Exposed so tests can compare against a
  //! direct cv::dnn forward pass.
  StatusOr<cv::Mat> Preprocess(const cv::Mat& bgr) const;

  const OnnxEmbedderConfig& config() const { return config_; }

  //! "xnnpack" or "opencv": what runs Embed's forward pass.
  const char* runtime() const { return quantized_ ? "xnnpack" : "opencv"; }

 private:
  OnnxEmbedder(OnnxEmbedderConfig config, std::vector<uchar> model_bytes);

  StatusOr<std::unique_ptr<cv::dnn::Net>> AcquireNet() const;
  void ReleaseNet(std::unique_ptr<cv::dnn::Net> net) const;
  StatusOr<std::unique_ptr<QuantizedNet>> AcquireQuantized() const;
  void ReleaseQuantized(std::unique_ptr<QuantizedNet> net) const;
  //! Compiles the model for XNNPACK as the config's runtime asks: true when
  //! Embed uses it.
  StatusOr<bool> CompileQuantized();
  StatusOr<search::Vector> RunQuantized(const cv::Mat& bgr) const;
  StatusOr<Outputs> Run(const cv::Mat& bgr, bool with_logits) const;
  StatusOr<search::Vector> ToVector(const cv::Mat& out, bool dequantize) const;

  OnnxEmbedderConfig config_;
  std::vector<uchar> model_bytes_;
  std::string version_;
  int dim_ = 0;
  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<cv::dnn::Net>> idle_nets_;
  bool quantized_ = false;
  mutable std::vector<std::unique_ptr<QuantizedNet>> idle_quantized_;
};

}  // namespace kenning::vision

#endif  // KENNING_VISION_ONNX_EMBEDDER_H_
