#ifndef KENNING_CLI_EVAL_SEQUENCES_H_
#define KENNING_CLI_EVAL_SEQUENCES_H_

#include <cstdint>
#include <filesystem>

#include "base/status_or.h"
#include "reasoning/evaluation_sequences.h"
#include "vision/camera_sweep.h"
#include "vision/visual_embedder.h"

namespace kenning::cli {

//! Camera sweeps over the first `per_class` photos (sorted by name) of every
//! class folder DIR/<class>/, embedded by `embedder`: photo p's sweep is
//! seeded by `seed` and its path relative to DIR, so it is the same in every
//! run. Cached under `cache` (keyed by the folder, the photos' count, the
//! sweep's options and seed, and the embedder's version): a rerun reads the
//! cache. Errors name the photo.
StatusOr<reasoning::SequenceSet> LoadOrEmbedSequences(
    const std::filesystem::path& dir, int per_class, const vision::CameraSweepOptions& sweep,
    uint64_t seed, const vision::VisualEmbedder& embedder, const std::filesystem::path& cache);

}  // namespace kenning::cli

#endif  // KENNING_CLI_EVAL_SEQUENCES_H_
