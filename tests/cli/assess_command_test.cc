// Runs the built `kenning assess` on a tiny fixture: two 4-d reference
// environments named with words of tests/data/vectors/small.glove.txt.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/kenning_binary.h"
#include "tests/ontology/temp_dir.h"

namespace kenning {
namespace {

namespace fs = std::filesystem;

using testing::KenningResult;

KenningResult Kenning(const std::string& args) { return testing::RunKenning(args); }

void Write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

class AssessCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(testing::KenningBinary())) {
      GTEST_SKIP() << "build the kenning executable first (ninja kenning)";
    }
    const fs::path d = dir_.path();
    Write(d / "refs.csv", "1,0,0,0\n0.9,0.1,0,0\n1,0,0.1,0\n0,0,0,1\n0,0.1,0,0.9\n0,0,0.1,1\n");
    Write(d / "labels.txt", "forest\nforest\nforest\nroom\nroom\nroom\n");
    ASSERT_EQ(Kenning("references import " + (d / "refs.csv").string() + " --labels " +
                      (d / "labels.txt").string() + " -o " + (d / "refs.knref").string() +
                      " --embedder-name fixture --embedder-version 1")
                  .exit_code,
              0);
    common_ = " --data " + (d / "data").string() + " --references " + (d / "refs.knref").string() +
              " --vectors " KENNING_TEST_DATA "/vectors/small.glove.txt --embedder gist";
  }
  ontology::TempDir dir_;
  std::string common_;
};

TEST_F(AssessCommandTest, JsonEmbeddingOfAnUnknownPlaceAsksAHuman) {
  const fs::path frame = dir_.path() / "frame.json";
  Write(frame, "[0.95, 0.05, 0.05, 0]");
  KenningResult r = Kenning("assess " + frame.string() + common_ + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "unknown");
  EXPECT_EQ(j["action"], "ask_human");
  EXPECT_EQ(j["p_known"], 0.0);
  EXPECT_EQ(j["method"], "default");
  EXPECT_FALSE(j.contains("prompt"));  // read-only without --record
}

TEST_F(AssessCommandTest, StatementExplainsTheVerdictInText) {
  ASSERT_EQ(Kenning("knowledge state --data " + (dir_.path() / "data").string() +
                    " 'not competent in forest'")
                .exit_code,
            0);
  const fs::path frame = dir_.path() / "frame.json";
  Write(frame, "{\"embedding\": [1, 0.02, 0, 0]}");
  KenningResult r = Kenning("assess " + frame.string() + common_);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("verdict     incompetent"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("looks like forest"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("action      request_assistance"), std::string::npos) << r.out;
}

TEST_F(AssessCommandTest, WrongDimensionAndMissingFileFail) {
  const fs::path frame = dir_.path() / "frame.json";
  Write(frame, "[1, 0, 0]");
  EXPECT_EQ(Kenning("assess " + frame.string() + common_).exit_code, 2);
  EXPECT_EQ(Kenning("assess " + (dir_.path() / "none.json").string() + common_).exit_code, 3);
}

}  // namespace
}  // namespace kenning
