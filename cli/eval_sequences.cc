#include "cli/eval_sequences.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "base/sha256.h"
#include "references/reference_set.h"
#include "vision/image_decoder.h"

namespace kenning::cli {
namespace {

namespace fs = std::filesystem;

bool IsImage(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

// The first 8 bytes of a SHA-256 as a seed.
uint64_t SeedOf(const std::string& text) {
  const std::string hex = Sha256Hex(text).substr(0, 16);
  return std::stoull(hex, nullptr, 16);
}

reasoning::SequenceSet FromReferenceSet(const references::ReferenceSet& set, int frames) {
  reasoning::SequenceSet out;
  for (size_t c = 0; c < set.environments.size(); ++c) {
    const references::ReferenceEnvironment& env = set.environments[c];
    out.classes.push_back(env.name);
    for (Eigen::Index row = 0; row + frames <= env.embeddings.rows(); row += frames) {
      out.label.push_back(static_cast<int>(c));
      out.frames.push_back(env.embeddings.middleRows(row, frames));
    }
  }
  return out;
}

}  // namespace

StatusOr<reasoning::SequenceSet> LoadOrEmbedSequences(const fs::path& dir, int per_class,
                                                      const vision::CameraSweepOptions& sweep,
                                                      uint64_t seed,
                                                      const vision::VisualEmbedder& embedder,
                                                      const fs::path& cache) {
  if (!fs::is_directory(dir)) {
    return NotFoundError("'" + dir.string() + "' is not an image folder (DIR/<class>/*.jpg)");
  }
  char options[160];
  std::snprintf(options, sizeof(options), "|%d|%d|%.6g|%.6g|%.6g|%llu", per_class, sweep.frames,
                sweep.window, sweep.zoom, sweep.brightness, static_cast<unsigned long long>(seed));
  const std::string key = Sha256Hex("sequences|" + fs::absolute(dir).lexically_normal().string() +
                                    options + "|" + embedder.version())
                              .substr(0, 16);
  const fs::path cached = cache / ("sequences-" + key + ".refs");
  if (fs::exists(cached)) {
    StatusOr<references::ReferenceSet> set = references::LoadReferenceSet(cached);
    if (set.ok()) return FromReferenceSet(*set, sweep.frames);
  }
  // The photos, class by class in name order.
  struct Photo {
    size_t env;
    fs::path path;
    std::string relative;
  };
  references::ReferenceSet set;
  set.embedder_name = embedder.name();
  set.embedder_version = embedder.version();
  set.dataset = dir.string() + " camera sweeps";
  set.dim = embedder.dim();
  std::vector<Photo> photos;
  std::vector<fs::path> classes;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory()) classes.push_back(e.path());
  }
  std::sort(classes.begin(), classes.end());
  for (const fs::path& c : classes) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(c)) {
      if (e.is_regular_file() && IsImage(e.path())) files.push_back(e.path());
    }
    if (files.empty()) continue;
    std::sort(files.begin(), files.end());
    files.resize(std::min(files.size(), static_cast<size_t>(per_class)));
    references::ReferenceEnvironment env;
    env.name = c.filename().string();
    for (const fs::path& f : files) {
      std::string rel = fs::relative(f, dir).string();
      photos.push_back({set.environments.size(), f, rel});
      for (int k = 0; k < sweep.frames; ++k)
        env.image_paths.push_back(rel + "#" + std::to_string(k));
    }
    set.environments.push_back(std::move(env));
  }
  if (photos.empty())
    return InvalidArgumentError("'" + dir.string() + "' has no class folders with images");

  std::vector<search::Matrix> embedded(photos.size());
  std::atomic<size_t> next{0};
  std::mutex error_mu;
  Status error;
  auto work = [&] {
    for (size_t i = next++; i < photos.size(); i = next++) {
      auto run = [&]() -> Status {
        KENNING_ASSIGN_OR_RETURN(cv::Mat photo, vision::ReadImageFile(photos[i].path));
        KENNING_ASSIGN_OR_RETURN(
            std::vector<cv::Mat> frames,
            vision::SimulateCameraSweep(photo, seed ^ SeedOf(photos[i].relative), sweep));
        KENNING_ASSIGN_OR_RETURN(embedded[i], embedder.EmbedBatch(frames));
        return Status::Ok();
      };
      Status s = run();
      if (!s.ok()) {
        std::lock_guard<std::mutex> lock(error_mu);
        if (error.ok()) error = s.WithContext(photos[i].path.string());
      }
    }
  };
  std::fprintf(stderr, "embedding %zu camera sweeps of %d frames (cached in %s)\n", photos.size(),
               sweep.frames, cached.string().c_str());
  std::vector<std::thread> pool;
  for (int t = 0; t < 2; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (!error.ok()) return error;
  for (size_t e = 0; e < set.environments.size(); ++e) {
    std::vector<const search::Matrix*> rows;
    for (size_t i = 0; i < photos.size(); ++i) {
      if (photos[i].env == e) rows.push_back(&embedded[i]);
    }
    search::Matrix& m = set.environments[e].embeddings;
    m.resize(static_cast<Eigen::Index>(rows.size()) * sweep.frames, set.dim);
    for (size_t k = 0; k < rows.size(); ++k) {
      m.middleRows(static_cast<Eigen::Index>(k) * sweep.frames, sweep.frames) = *rows[k];
    }
  }
  std::error_code ec;
  fs::create_directories(cache, ec);
  if (!ec)
    (void)references::SaveReferenceSet(set, cached);  // a cache: failing to write only costs time
  return FromReferenceSet(set, sweep.frames);
}

}  // namespace kenning::cli
