#ifndef KENNING_TESTS_REASONING_TOY_WORLD_H_
#define KENNING_TESTS_REASONING_TOY_WORLD_H_

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "reasoning/competence_service.h"
#include "search/types.h"
#include "wordvec/word_vectors.h"

namespace kenning::testing {

//! The toy worlds' word space (3-d GloVe text written to `dir`/words.txt):
//! the reference environments office (0, 1, 0), kitchen (0, 0.8, 0.6) and
//! forest (1, 0, 0), then the lines of `more` ("nature 0.9 0 0.1\n", ...).
//! Null, with a test failure, when the file cannot be read back.
inline std::unique_ptr<wordvec::WordVectors> ToyWords(const std::filesystem::path& dir,
                                                      const std::string& more = "") {
  std::ofstream(dir / "words.txt") << "office 0 1 0\nkitchen 0 0.8 0.6\nforest 1 0 0\n" << more;
  auto vectors = wordvec::WordVectors::Load(dir / "words.txt", wordvec::VectorFormat::kGlove);
  EXPECT_TRUE(vectors.ok()) << vectors.status().ToString();
  if (!vectors.ok()) return nullptr;
  return std::make_unique<wordvec::WordVectors>(*std::move(vectors));
}

//! Four reference images in a 0.5 square with corner (x, y).
inline search::Matrix ToyCluster(float x, float y) {
  return (search::Matrix(4, 2) << x, y, x + 0.5f, y, x, y + 0.5f, x + 0.5f, y + 0.5f).finished();
}

//! The toy world's service: references office at (0, 0), kitchen at (0, 6)
//! and forest at (6, 0), each a ToyCluster, 2-d "toy-2d" embeddings, under
//! `method` with word space `semantic` (which must outlive the service).
inline reasoning::ServiceOptions ToyServiceOptions(const reasoning::MethodConfig& method,
                                                   const reasoning::SemanticSpace* semantic) {
  reasoning::ServiceOptions options;
  options.method = method;
  options.references = {
      {"office", ToyCluster(0, 0)}, {"kitchen", ToyCluster(0, 6)}, {"forest", ToyCluster(6, 0)}};
  options.references_name = "toy";
  options.embedder = "toy-2d";
  options.semantic = semantic;
  return options;
}

}  // namespace kenning::testing

#endif  // KENNING_TESTS_REASONING_TOY_WORLD_H_
