#include "tests/server/axis_references.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/kenning_binary.h"
#include "vision/gist_embedder.h"

namespace kenning::testing {

std::filesystem::path WriteAxisReferences(const std::filesystem::path& dir, int dim,
                                          uint32_t seed) {
  std::ofstream csv(dir / "refs.csv"), labels(dir / "labels.txt");
  std::mt19937 random(seed);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  const char* names[] = {"forest", "room", "woods"};
  for (int e = 0; e < 3; ++e) {
    for (int row = 0; row < 4; ++row) {
      for (int d = 0; d < dim; ++d) csv << (d ? "," : "") << (d == e ? 1.0f : 0.0f) + noise(random);
      csv << "\n";
      labels << names[e] << "\n";
    }
  }
  csv.close();
  labels.close();
  const std::filesystem::path refs = dir / "refs.knref";
  KenningResult r = RunKenning("references import " + (dir / "refs.csv").string() + " --labels " +
                               (dir / "labels.txt").string() + " -o " + refs.string() +
                               " --embedder-name gist --embedder-version '" +
                               vision::GistEmbedder().version() + "'");
  if (r.exit_code != 0) {
    ADD_FAILURE() << r.out;
    return {};
  }
  return refs;
}

std::vector<float> RandomDirection(std::mt19937& random, int dim) {
  std::normal_distribution<float> normal;
  std::vector<float> v(dim);
  for (float& x : v) x = normal(random);
  return v;
}

}  // namespace kenning::testing
