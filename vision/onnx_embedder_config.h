#ifndef KENNING_VISION_ONNX_EMBEDDER_CONFIG_H_
#define KENNING_VISION_ONNX_EMBEDDER_CONFIG_H_

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "base/status_or.h"

namespace kenning::vision {

//! How an ONNX CNN turns an image into an embedding. Loaded from a small JSON
//! file (vision/models/mobilenetv2.json is the shipped example):
//!
//!   name            short name ("mobilenetv2")
//!   model           .onnx path: absolute, else relative to SharedDataPath(),
//!                   else relative to the config file's folder
//!   input_width/height   network input size in pixels
//!   channel_order   "RGB" or "BGR": the order the network expects
//!   scale           pixel value multiplier (1/255 maps 0..255 to 0..1)
//!   mean, std       per-channel, in the network's channel order, applied
//!                   after scale: x = (pixel * scale - mean) / std
//!   resize          only "shorter_side_then_center_crop": the shorter side
//!                   is resized to the input size, then the centre is cropped
//!   embedding_layer layer whose output is the embedding
//!   logits_layer    optional layer with class scores (for checks)
//!   dequantize      optional {offset, scale}: an int8 layer output v becomes
//!                   (v + offset) * scale
//!   dim             optional expected embedding length, checked at load
//!   runtime         optional "auto" (the default: XNNPACK when the model is
//!                   an int8 QLinear graph it can run up to the embedding
//!                   layer, else OpenCV DNN), "xnnpack" or "opencv"
struct OnnxEmbedderConfig {
  struct Dequantize {
    double offset = 0;
    double scale = 1;
  };

  std::string name;
  std::filesystem::path model_path;  //!< resolved; the file exists
  int input_width = 224;
  int input_height = 224;
  bool rgb = true;
  double scale = 1.0 / 255.0;
  std::array<double, 3> mean = {0, 0, 0};
  std::array<double, 3> std = {1, 1, 1};
  std::string embedding_layer;
  std::string logits_layer;  //!< empty when absent
  std::optional<Dequantize> dequantize;
  int dim = 0;  //!< 0 when not given
  enum class Runtime { kAuto, kXnnpack, kOpenCv };
  Runtime runtime = Runtime::kAuto;

  //! Every field except the model path, in a fixed order: two configs that
  //! preprocess identically have the same canonical form on any machine.
  std::string Canonical() const;
};

//! Parses a config from JSON text. `config_dir` is the folder used as the last
//! resort for a relative model path. InvalidArgument for a malformed or
//! incomplete config, NotFound when the model file is nowhere.
StatusOr<OnnxEmbedderConfig> ParseOnnxEmbedderConfig(std::string_view json_text,
                                                     const std::filesystem::path& config_dir);

//! Reads and parses a config file.
StatusOr<OnnxEmbedderConfig> LoadOnnxEmbedderConfig(const std::filesystem::path& path);

//! The config of the shared MobileNetV2 int8 model (the same text as the shipped
//! vision/models/mobilenetv2.json), resolved against SharedDataPath(), or
//! against `model_override` when not empty.
StatusOr<OnnxEmbedderConfig> MobileNetV2Config(const std::filesystem::path& model_override = {});

//! The JSON text of the built-in MobileNetV2 config.
std::string_view MobileNetV2ConfigJson();

}  // namespace kenning::vision

#endif  // KENNING_VISION_ONNX_EMBEDDER_CONFIG_H_
