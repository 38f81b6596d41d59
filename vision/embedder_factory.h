#ifndef KENNING_VISION_EMBEDDER_FACTORY_H_
#define KENNING_VISION_EMBEDDER_FACTORY_H_

#include <filesystem>
#include <memory>
#include <string_view>

#include "base/status_or.h"
#include "vision/visual_embedder.h"

namespace kenning::vision {

//! Builds a visual embedder from a CLI/config name:
//!   "mobilenetv2"  the shared MobileNetV2 int8 model (models/mobilenetv2-12-int8.onnx
//!                  under SharedDataPath(), or `model_path` when not empty)
//!   "gist"         the built-in GistEmbedder (no model file)
//!   a path to a .json config   an OnnxEmbedder configured by that file
//! InvalidArgument for an unknown name, NotFound for a missing model/config.
StatusOr<std::unique_ptr<VisualEmbedder>> MakeEmbedder(
    std::string_view spec, const std::filesystem::path& model_path = {});

}  // namespace kenning::vision

#endif  // KENNING_VISION_EMBEDDER_FACTORY_H_
