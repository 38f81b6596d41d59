#ifndef KENNING_TESTS_REASONING_TOY_WORDS_H_
#define KENNING_TESTS_REASONING_TOY_WORDS_H_

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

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

}  // namespace kenning::testing

#endif  // KENNING_TESTS_REASONING_TOY_WORDS_H_
