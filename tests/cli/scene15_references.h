#ifndef KENNING_TESTS_CLI_SCENE15_REFERENCES_H_
#define KENNING_TESTS_CLI_SCENE15_REFERENCES_H_

#include <unistd.h>

#include <filesystem>
#include <string>

#include "base/sha256.h"
#include "tests/kenning_binary.h"
#include "vision/embedder_factory.h"

namespace kenning::testing {

//! A small reference set from scene15 train (MobileNetV2, 40 photos per
//! environment), built once per embedder version and cached in the build dir:
//! the same file, built the same way, as the page test's
//! (tests/web/web_test.mjs). Empty when the build failed.
inline std::filesystem::path Scene15References(const std::filesystem::path& train) {
  namespace fs = std::filesystem;
  auto embedder = vision::MakeEmbedder("mobilenetv2", {});
  if (!embedder.ok()) return {};
  const fs::path file =
      fs::path(KENNING_BINARY_DIR) /
      ("web-test-references-" + Sha256Hex((*embedder)->version()).substr(0, 8) + ".knref");
  if (!fs::exists(file)) {
    // Tests run side by side: each builds its own partial file, the first rename wins.
    const fs::path partial = file.string() + "." + std::to_string(::getpid()) + ".partial";
    KenningResult r = RunKenning("references build " + train.string() + " -o " + partial.string() +
                                 " --embedder mobilenetv2 --limit 40 --no-progress "
                                 "--dataset scene15-train-40");
    if (r.exit_code != 0) return {};
    fs::rename(partial, file);
  }
  return file;
}

}  // namespace kenning::testing

#endif  // KENNING_TESTS_CLI_SCENE15_REFERENCES_H_
