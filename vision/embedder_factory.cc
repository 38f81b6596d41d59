#include "vision/embedder_factory.h"

#include <string>

#include "vision/gist_embedder.h"
#include "vision/onnx_embedder.h"

namespace kenning::vision {
namespace {

StatusOr<std::unique_ptr<VisualEmbedder>> FromConfig(StatusOr<OnnxEmbedderConfig> config) {
  if (!config.ok()) return config.status();
  KENNING_ASSIGN_OR_RETURN(std::unique_ptr<OnnxEmbedder> e, OnnxEmbedder::Create(*config));
  return std::unique_ptr<VisualEmbedder>(std::move(e));
}

}  // namespace

StatusOr<std::unique_ptr<VisualEmbedder>> MakeEmbedder(std::string_view spec,
                                                       const std::filesystem::path& model_path) {
  if (spec == "gist") return std::unique_ptr<VisualEmbedder>(std::make_unique<GistEmbedder>());
  if (spec == "mobilenetv2") return FromConfig(MobileNetV2Config(model_path));
  std::filesystem::path path(spec);
  if (path.extension() == ".json") return FromConfig(LoadOnnxEmbedderConfig(path));
  return InvalidArgumentError("unknown embedder '" + std::string(spec) +
                              "'; use mobilenetv2, gist or a path to an embedder .json config");
}

}  // namespace kenning::vision
