#ifndef KENNING_TESTS_WORDVEC_VECTOR_TEST_FIXTURE_H_
#define KENNING_TESTS_WORDVEC_VECTOR_TEST_FIXTURE_H_

// The hand-written vocabulary of tests/data/vectors (see its README) and a
// scratch folder for files a test writes.

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include "wordvec/word_vectors.h"

namespace kenning::testing {

struct FixtureWord {
  const char* word;
  std::array<float, 4> vector;
};

// Index = position in every fixture file.
inline constexpr FixtureWord kFixtureWords[] = {
    {"the", {1, 0, 0, 0}},     {"forest", {0, 2, 0, 0}},
    {"room", {0, 0, 0, 1}},    {"woods", {0, 1, 1, 0}},
    {"living", {3, 0, 4, 0}},  {"city", {0.5f, 0.5f, 0.5f, 0.5f}},
    {"inside", {-1, 0, 0, 0}}, {"Forest", {0, 0, 0, -2}},
    {"nature", {0, 3, 0, 4}},  {"livingroom", {0.25f, -0.5f, 0, 0}},
    {"words", {0, 0, -1, 0}},  {"caf\xc3\xa9", {0, 0, 0, 0.5f}},
};
inline constexpr size_t kFixtureCount = std::size(kFixtureWords);

inline std::filesystem::path FixturePath(const std::string& name) {
  return std::filesystem::path(KENNING_TEST_DATA) / "vectors" / name;
}

// Loads a fixture file (any format), failing the test when it does not load.
inline wordvec::WordVectors LoadFixture(const std::string& name) {
  StatusOr<wordvec::WordVectors> v = wordvec::WordVectors::Load(FixturePath(name));
  EXPECT_TRUE(v.ok()) << v.status().ToString();
  return std::move(v).value();
}

// A fresh folder under the system temp dir, removed at the end of the test.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("kenning-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }

  const std::filesystem::path& path() const { return path_; }

  // Writes `bytes` to a file in the folder and returns its path.
  std::filesystem::path Write(const std::string& name, const std::string& bytes) const {
    std::filesystem::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace kenning::testing

#endif  // KENNING_TESTS_WORDVEC_VECTOR_TEST_FIXTURE_H_
