// Embedding throughput per visual embedder on scene15 images (images/s with
// 1 and 2 threads sharing one embedder), plus the other stages of a JPEG
// request, one thread each (Stage/...): base64, decoding, MobileNetV2's
// preprocessing (resize, crop, normalisation) and the thumbnail. Images are read
// from <shared>/datasets/scene15/train and decoded once before timing the
// embedders. Skips (prints a note) without the shared data.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "base/base64.h"
#include "base/paths.h"
#include "vision/embedder_factory.h"
#include "vision/image_decoder.h"
#include "vision/onnx_embedder.h"
#include "vision/thumbnail.h"

namespace kenning {
namespace {

constexpr int kImages = 60;  // 4 per class

struct Corpus {
  std::vector<std::vector<uint8_t>> bytes;
  std::vector<cv::Mat> images;
};

const Corpus& Images() {
  static const Corpus corpus = [] {
    Corpus c;
    auto train = FindSharedData("datasets/scene15/train");
    if (!train) return c;
    std::vector<std::filesystem::path> dirs;
    for (const auto& d : std::filesystem::directory_iterator(*train)) dirs.push_back(d.path());
    std::sort(dirs.begin(), dirs.end());
    for (const auto& d : dirs) {
      std::vector<std::filesystem::path> files;
      for (const auto& f : std::filesystem::directory_iterator(d)) files.push_back(f.path());
      std::sort(files.begin(), files.end());
      for (size_t i = 0; i < files.size() && i < kImages / 15; ++i) {
        std::ifstream in(files[i], std::ios::binary);
        c.bytes.emplace_back((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
        c.images.push_back(*vision::DecodeImage(c.bytes.back()));
      }
    }
    return c;
  }();
  return corpus;
}

const vision::VisualEmbedder& Embedder(const char* name) {
  static std::map<std::string, std::unique_ptr<vision::VisualEmbedder>> cache;
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  auto& e = cache[name];
  if (!e) e = std::move(vision::MakeEmbedder(name)).value();
  return *e;
}

// Each benchmark thread embeds images in turn from the shared corpus with the
// one shared embedder (OnnxEmbedder gives each concurrent caller its own net).
// With `decode`, each image is decoded from its JPEG bytes first, as the
// server does for a JPEG request (EmbedJpeg/...).
void Embed(benchmark::State& state, const char* name, bool decode) {
  const Corpus& corpus = Images();
  if (corpus.images.empty() ||
      (std::string(name) == "mobilenetv2" && !FindSharedData("models/mobilenetv2-12-int8.onnx"))) {
    state.SkipWithError("needs scene15 and the model under the shared data path");
    return;
  }
  const vision::VisualEmbedder& embedder = Embedder(name);
  size_t i = static_cast<size_t>(state.thread_index());
  for (auto _ : state) {
    const size_t at = i % corpus.images.size();
    if (decode) {
      StatusOr<cv::Mat> image = vision::DecodeImage(corpus.bytes[at]);
      benchmark::DoNotOptimize(embedder.Embed(*image));
    } else {
      benchmark::DoNotOptimize(embedder.Embed(corpus.images[at]));
    }
    i += static_cast<size_t>(state.threads());
  }
  state.SetItemsProcessed(state.iterations());
}
// Every embedding row: 1 and 2 threads sharing the embedder, wall time.
void OneAndTwoThreads(benchmark::internal::Benchmark* b) {
  b->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3);
}
BENCHMARK_CAPTURE(Embed, mobilenetv2, "mobilenetv2", false)->Apply(OneAndTwoThreads);
BENCHMARK_CAPTURE(Embed, mobilenetv2_jpeg, "mobilenetv2", true)
    ->Name("EmbedJpeg/mobilenetv2")
    ->Apply(OneAndTwoThreads);
BENCHMARK_CAPTURE(Embed, gist, "gist", false)->Apply(OneAndTwoThreads);

// One stage of a JPEG request over the corpus, one image after another.
template <typename F>
void Stage(benchmark::State& state, F stage) {
  const Corpus& corpus = Images();
  if (corpus.bytes.empty()) {
    state.SkipWithError("needs scene15 under the shared data path");
    return;
  }
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(stage(corpus, i++ % corpus.bytes.size()));
  state.SetItemsProcessed(state.iterations());
}

void Decode(benchmark::State& state) {
  Stage(state, [](const Corpus& c, size_t i) { return vision::DecodeImage(c.bytes[i]); });
}
BENCHMARK(Decode)->Name("Stage/decode")->Unit(benchmark::kMicrosecond);

void Base64(benchmark::State& state) {
  std::vector<std::string> encoded;
  for (const auto& b : Images().bytes) {
    encoded.push_back(
        Base64Encode(std::string_view(reinterpret_cast<const char*>(b.data()), b.size())));
  }
  Stage(state, [&](const Corpus&, size_t i) { return Base64Decode(encoded[i]); });
}
BENCHMARK(Base64)->Name("Stage/base64_decode")->Unit(benchmark::kMicrosecond);

void Preprocess(benchmark::State& state) {
  if (!FindSharedData("models/mobilenetv2-12-int8.onnx")) {
    state.SkipWithError("needs the model under the shared data path");
    return;
  }
  const auto& onnx = dynamic_cast<const vision::OnnxEmbedder&>(Embedder("mobilenetv2"));
  Stage(state, [&](const Corpus& c, size_t i) { return onnx.Preprocess(c.images[i]); });
}
BENCHMARK(Preprocess)->Name("Stage/preprocess_mobilenetv2")->Unit(benchmark::kMicrosecond);

void Thumbnail(benchmark::State& state) {
  Stage(state, [](const Corpus& c, size_t i) { return vision::EncodeThumbnail(c.images[i]); });
}
BENCHMARK(Thumbnail)->Name("Stage/thumbnail")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kenning

BENCHMARK_MAIN();
