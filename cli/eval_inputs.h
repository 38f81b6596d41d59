#ifndef KENNING_CLI_EVAL_INPUTS_H_
#define KENNING_CLI_EVAL_INPUTS_H_

#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "base/status_or.h"
#include "references/reference_set.h"
#include "vision/visual_embedder.h"

namespace kenning::cli {

//! What every evaluation command reads its data with.
struct EvalInputs {
  std::string vectors = "var/vectors/wink-100d.kvec";
  std::string embedder = "mobilenetv2";
  std::string cache = "var/cache";
};

//! --vectors, --embedder and --cache into `inputs` (which must outlive the
//! command); `cache_help` says what the cache holds.
void AddEvalInputOptions(CLI::App* cmd, EvalInputs* inputs, const std::string& cache_help);

//! The images of `folder` (one sub-folder per environment) embedded by
//! `embedder`: read from `cache` when an earlier run stored them (the file
//! `<prefix><16 hex digits>.refs`, keyed by the folder's absolute path and
//! the embedder's version), else built and stored there. Failing to store
//! only costs time.
StatusOr<references::ReferenceSet> EmbeddedFolder(const std::filesystem::path& folder,
                                                  const vision::VisualEmbedder& embedder,
                                                  const std::string& cache,
                                                  const std::string& prefix);

}  // namespace kenning::cli

#endif  // KENNING_CLI_EVAL_INPUTS_H_
