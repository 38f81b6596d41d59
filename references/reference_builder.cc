#include "references/reference_builder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "base/cores.h"
#include "base/progress.h"
#include "vision/image_decoder.h"

namespace kenning::references {
namespace {

struct Job {
  int environment;
  Eigen::Index row;
  std::filesystem::path path;
};

}  // namespace

StatusOr<ReferenceSet> BuildReferenceSet(const std::filesystem::path& dir,
                                         const vision::VisualEmbedder& embedder,
                                         const ReferenceBuildOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return NotFoundError("image folder " + dir.string() + " does not exist");
  }
  std::vector<std::filesystem::path> env_dirs;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_directory()) env_dirs.push_back(entry.path());
  }
  std::sort(env_dirs.begin(), env_dirs.end());

  ReferenceSet set;
  set.embedder_name = embedder.name();
  set.embedder_version = embedder.version();
  set.dim = embedder.dim();
  set.dataset = options.dataset.empty() ? dir.filename().string() : options.dataset;
  std::vector<Job> jobs;
  for (const auto& env_dir : env_dirs) {
    std::vector<std::filesystem::path> images;
    for (const auto& entry : std::filesystem::directory_iterator(env_dir, ec)) {
      if (entry.is_regular_file() && vision::IsImageFileName(entry.path()))
        images.push_back(entry.path());
    }
    if (images.empty()) continue;
    std::sort(images.begin(), images.end());
    if (options.max_per_environment > 0 &&
        static_cast<int>(images.size()) > options.max_per_environment) {
      images.resize(options.max_per_environment);
    }
    ReferenceEnvironment e;
    e.name = env_dir.filename().string();
    e.phrase = DefaultPhrase(e.name);
    e.embeddings.resize(static_cast<Eigen::Index>(images.size()), set.dim);
    for (size_t i = 0; i < images.size(); ++i) {
      e.image_paths.push_back(std::filesystem::relative(images[i], dir).string());
      jobs.push_back(
          {static_cast<int>(set.environments.size()), static_cast<Eigen::Index>(i), images[i]});
    }
    set.environments.push_back(std::move(e));
  }
  if (jobs.empty()) {
    return InvalidArgumentError("no images found in " + dir.string() +
                                "; expected DIR/<environment>/*.jpg");
  }

  // Workers take the next job from a shared counter; the calling thread only
  // draws the progress bar (Progress is single-owner).
  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  Status first_error;
  auto work = [&] {
    for (size_t j = next++; j < jobs.size() && !failed; j = next++) {
      const Job& job = jobs[j];
      StatusOr<search::Vector> v = [&]() -> StatusOr<search::Vector> {
        KENNING_ASSIGN_OR_RETURN(cv::Mat image, vision::ReadImageFile(job.path, options.decode));
        StatusOr<search::Vector> e = embedder.Embed(image);
        if (!e.ok()) return e.status().WithContext(job.path.string());
        return e;
      }();
      if (!v.ok()) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!failed.exchange(true)) first_error = v.status();
        return;
      }
      set.environments[job.environment].embeddings.row(job.row) = v->transpose();
      ++done;
    }
  };
  int threads = options.threads > 0 ? options.threads : Cores();
  threads = std::min<int>(threads, static_cast<int>(jobs.size()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(work);
  if (options.progress) {
    Progress progress("embedding " + set.dataset + " (" + embedder.name() + ")", jobs.size());
    while (done + (failed ? jobs.size() : 0) < jobs.size()) {
      progress.Update(done);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (auto& t : pool) t.join();
    if (!failed) progress.Finish();
  } else {
    for (auto& t : pool) t.join();
  }
  if (failed) return first_error;
  if (options.places != nullptr) options.places->Tag(set);
  return set;
}

}  // namespace kenning::references
