// `kenning embed`: embed image files with a visual embedder.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "references/npy_reader.h"
#include "vision/embedder_factory.h"
#include "vision/image_decoder.h"

namespace kenning::cli {
namespace {

struct EmbedOptions {
  std::vector<std::string> images;
  std::string embedder = "mobilenetv2", model, npy;
  bool json = false;
};

void RunEmbed(const EmbedOptions& o) {
  StatusOr<std::unique_ptr<vision::VisualEmbedder>> embedder =
      vision::MakeEmbedder(o.embedder, o.model);
  if (!embedder.ok()) Fail(embedder.status());
  search::Matrix all(static_cast<Eigen::Index>(o.images.size()), (*embedder)->dim());
  for (size_t i = 0; i < o.images.size(); ++i) {
    StatusOr<cv::Mat> image = vision::ReadImageFile(o.images[i]);
    if (!image.ok()) Fail(image.status());
    StatusOr<search::Vector> v = (*embedder)->Embed(*image);
    if (!v.ok()) Fail(v.status().WithContext(o.images[i]));
    all.row(static_cast<Eigen::Index>(i)) = v->transpose();
  }
  if (!o.npy.empty()) {
    Status written = references::WriteNpyFloat32(all, o.npy);
    if (!written.ok()) Fail(written);
  }
  if (o.json) {
    nlohmann::json out = {{"embedder", (*embedder)->name()},
                          {"version", (*embedder)->version()},
                          {"dim", (*embedder)->dim()},
                          {"images", nlohmann::json::array()}};
    for (size_t i = 0; i < o.images.size(); ++i) {
      const auto row = all.row(static_cast<Eigen::Index>(i));
      out["images"].push_back(
          {{"path", o.images[i]}, {"embedding", std::vector<float>(row.begin(), row.end())}});
    }
    std::printf("%s\n", out.dump().c_str());
    return;
  }
  std::printf("embedder %s (%s), %d-d\n", (*embedder)->name().c_str(),
              (*embedder)->version().c_str(), (*embedder)->dim());
  for (size_t i = 0; i < o.images.size(); ++i) {
    const auto row = all.row(static_cast<Eigen::Index>(i));
    std::printf("%s  norm %.4f  [%.4f, %.4f, %.4f, ...]\n", o.images[i].c_str(), row.norm(), row[0],
                row[1], row[2]);
  }
  if (!o.npy.empty())
    std::printf("wrote %s (%zu × %d float32)\n", o.npy.c_str(), o.images.size(),
                (*embedder)->dim());
}

static CommandRegistration reg(Command("embed").order, [](CLI::App& root) {
  auto o = std::make_shared<EmbedOptions>();
  auto* sub = AddCommand(root, "embed");
  sub->add_option("images", o->images, "Image files")->required();
  sub->add_option("--embedder", o->embedder, "mobilenetv2, gist or an embedder .json config");
  sub->add_option("--model", o->model, "ONNX model path for mobilenetv2 (default: shared data)");
  sub->add_option("--npy", o->npy, "Also write the embeddings as an (n, dim) float32 .npy");
  sub->add_flag("--json", o->json, "Print every vector as JSON");
  sub->callback([o] { RunEmbed(*o); });
});

}  // namespace
}  // namespace kenning::cli
