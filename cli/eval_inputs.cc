#include "cli/eval_inputs.h"

#include <cstdio>
#include <system_error>
#include <utility>

#include "base/sha256.h"
#include "references/reference_builder.h"

namespace kenning::cli {

namespace fs = std::filesystem;

void AddEvalInputOptions(CLI::App* cmd, EvalInputs* inputs, const std::string& cache_help) {
  cmd->add_option("--vectors", inputs->vectors, "Word vectors (.kvec)")->capture_default_str();
  cmd->add_option("--embedder", inputs->embedder, "mobilenetv2, gist or an ONNX config")
      ->capture_default_str();
  cmd->add_option("--cache", inputs->cache, cache_help)->capture_default_str();
}

StatusOr<references::ReferenceSet> EmbeddedFolder(const fs::path& folder,
                                                  const vision::VisualEmbedder& embedder,
                                                  const std::string& cache,
                                                  const std::string& prefix) {
  const std::string key =
      Sha256Hex(fs::absolute(folder).lexically_normal().string() + "|" + embedder.version());
  const fs::path cached = fs::path(cache) / (prefix + key.substr(0, 16) + ".refs");
  if (auto set = references::LoadReferenceSet(cached); set.ok()) return *std::move(set);
  std::fprintf(stderr, "kenning: embedding %s (once; cached in %s)\n", folder.c_str(),
               cached.c_str());
  references::ReferenceBuildOptions options;
  options.dataset = folder.string();
  options.progress = true;
  KENNING_ASSIGN_OR_RETURN(references::ReferenceSet set,
                           references::BuildReferenceSet(folder, embedder, options));
  std::error_code ec;
  fs::create_directories(cache, ec);
  if (!ec) (void)references::SaveReferenceSet(set, cached);
  return set;
}

}  // namespace kenning::cli
