#include "vision/onnx_embedder_config.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/paths.h"

namespace kenning::vision {
namespace {

// Must stay identical in meaning to vision/models/mobilenetv2.json (a test
// compares the two).
constexpr std::string_view kMobileNetV2Json = R"({
  "name": "mobilenetv2",
  "model": "models/mobilenetv2-12-int8.onnx",
  "input_width": 224,
  "input_height": 224,
  "channel_order": "RGB",
  "scale": 0.00392156862745098,
  "mean": [0.485, 0.456, 0.406],
  "std": [0.229, 0.224, 0.225],
  "resize": "shorter_side_then_center_crop",
  "embedding_layer": "onnx_node!Reshape_103",
  "logits_layer": "output",
  "dequantize": {"offset": 128, "scale": 0.019110054},
  "dim": 1280
})";

StatusOr<std::array<double, 3>> Triple(const nlohmann::json& j, const char* key,
                                       std::array<double, 3> fallback) {
  if (!j.contains(key)) return fallback;
  const nlohmann::json& v = j.at(key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number()) {
    return InvalidArgumentError(std::string("'") + key + "' must be an array of 3 numbers");
  }
  return std::array<double, 3>{v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

StatusOr<std::filesystem::path> ResolveModel(const std::filesystem::path& model,
                                             const std::filesystem::path& config_dir) {
  std::error_code ec;
  if (model.is_absolute()) {
    if (std::filesystem::is_regular_file(model, ec)) return model;
    return NotFoundError("ONNX model " + model.string() + " does not exist");
  }
  for (const std::filesystem::path& base : {SharedDataPath(), config_dir}) {
    if (base.empty()) continue;
    std::filesystem::path candidate = base / model;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return NotFoundError("ONNX model '" + model.string() + "' not found under the shared data path " +
                       SharedDataPath().string() + " (set KENNING_SHARED) or beside the config");
}

StatusOr<OnnxEmbedderConfig> FromJson(const nlohmann::json& j,
                                      const std::filesystem::path& config_dir) {
  if (!j.is_object()) return InvalidArgumentError("embedder config must be a JSON object");
  OnnxEmbedderConfig c;
  for (const char* key : {"name", "model", "embedding_layer"}) {
    if (!j.contains(key) || !j.at(key).is_string() || j.at(key).get<std::string>().empty()) {
      return InvalidArgumentError(std::string("embedder config needs a non-empty string '") + key +
                                  "'");
    }
  }
  c.name = j.at("name").get<std::string>();
  c.embedding_layer = j.at("embedding_layer").get<std::string>();
  c.logits_layer = j.value("logits_layer", std::string());
  c.input_width = j.value("input_width", 224);
  c.input_height = j.value("input_height", 224);
  if (c.input_width <= 0 || c.input_height <= 0 || c.input_width > 4096 || c.input_height > 4096) {
    return InvalidArgumentError("input_width/input_height must be in 1..4096");
  }
  std::string order = j.value("channel_order", std::string("RGB"));
  if (order != "RGB" && order != "BGR") {
    return InvalidArgumentError("channel_order must be \"RGB\" or \"BGR\", got \"" + order + "\"");
  }
  c.rgb = order == "RGB";
  c.scale = j.value("scale", 1.0 / 255.0);
  KENNING_ASSIGN_OR_RETURN(c.mean, Triple(j, "mean", {0, 0, 0}));
  KENNING_ASSIGN_OR_RETURN(c.std, Triple(j, "std", {1, 1, 1}));
  for (double s : c.std) {
    if (!(s > 0)) return InvalidArgumentError("every 'std' entry must be > 0");
  }
  std::string resize = j.value("resize", std::string("shorter_side_then_center_crop"));
  if (resize != "shorter_side_then_center_crop") {
    return InvalidArgumentError("resize must be \"shorter_side_then_center_crop\", got \"" +
                                resize + "\"");
  }
  if (j.contains("dequantize")) {
    const nlohmann::json& d = j.at("dequantize");
    if (!d.is_object() || !d.contains("offset") || !d.contains("scale") ||
        !d.at("offset").is_number() || !d.at("scale").is_number()) {
      return InvalidArgumentError("'dequantize' must be {\"offset\": number, \"scale\": number}");
    }
    c.dequantize =
        OnnxEmbedderConfig::Dequantize{d.at("offset").get<double>(), d.at("scale").get<double>()};
  }
  c.dim = j.value("dim", 0);
  const std::string runtime = j.value("runtime", std::string("auto"));
  if (runtime == "xnnpack") {
    c.runtime = OnnxEmbedderConfig::Runtime::kXnnpack;
  } else if (runtime == "opencv") {
    c.runtime = OnnxEmbedderConfig::Runtime::kOpenCv;
  } else if (runtime != "auto") {
    return InvalidArgumentError("runtime must be \"auto\", \"xnnpack\" or \"opencv\", got \"" +
                                runtime + "\"");
  }
  KENNING_ASSIGN_OR_RETURN(c.model_path,
                           ResolveModel(j.at("model").get<std::string>(), config_dir));
  return c;
}

}  // namespace

std::string OnnxEmbedderConfig::Canonical() const {
  std::ostringstream out;
  out.precision(9);
  out << name << ";in=" << input_width << "x" << input_height << (rgb ? ";RGB" : ";BGR")
      << ";scale=" << scale << ";mean=" << mean[0] << "," << mean[1] << "," << mean[2]
      << ";std=" << std[0] << "," << std[1] << "," << std[2] << ";crop=shorter_side"
      << ";layer=" << embedding_layer;
  if (dequantize) out << ";deq=" << dequantize->offset << "," << dequantize->scale;
  return out.str();
}

StatusOr<OnnxEmbedderConfig> ParseOnnxEmbedderConfig(std::string_view json_text,
                                                     const std::filesystem::path& config_dir) {
  nlohmann::json j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return InvalidArgumentError("embedder config is not valid JSON");
  try {
    return FromJson(j, config_dir);
  } catch (const nlohmann::json::exception& e) {
    return InvalidArgumentError(std::string("embedder config has a field of the wrong type: ") +
                                e.what());
  }
}

StatusOr<OnnxEmbedderConfig> LoadOnnxEmbedderConfig(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return NotFoundError("cannot open embedder config " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  StatusOr<OnnxEmbedderConfig> c = ParseOnnxEmbedderConfig(text.str(), path.parent_path());
  if (!c.ok()) return c.status().WithContext(path.string());
  return c;
}

std::string_view MobileNetV2ConfigJson() { return kMobileNetV2Json; }

StatusOr<OnnxEmbedderConfig> MobileNetV2Config(const std::filesystem::path& model_override) {
  if (model_override.empty()) return ParseOnnxEmbedderConfig(kMobileNetV2Json, {});
  nlohmann::json j = nlohmann::json::parse(kMobileNetV2Json);
  j["model"] = std::filesystem::absolute(model_override).string();
  return FromJson(j, {});
}

}  // namespace kenning::vision
