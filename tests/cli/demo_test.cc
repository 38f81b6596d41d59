// Runs the built `kenning demo --self-start` headless on the default route
// (office, competent; then kitchen, not; two passes) and checks the paper's
// claim from its --json summary: the robot asks when it meets an environment
// type for the first time, is never told to go on where it is not competent,
// and on the second pass needs no more asks than on the first.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "base/paths.h"
#include "tests/cli/scene15_references.h"
#include "tests/kenning_binary.h"
#include "tests/ontology/temp_dir.h"

namespace kenning {
namespace {

namespace fs = std::filesystem;

// The built-in gist embedder is too weak for this claim: it takes a kitchen
// for an office; MobileNetV2 references (tests/cli/scene15_references.h).
TEST(DemoCommandTest, AsksInNewEnvironmentsAndNoMoreOnTheSecondPass) {
  if (!fs::exists(testing::KenningBinary())) GTEST_SKIP() << "build kenning first (ninja kenning)";
  const auto train = FindSharedData("datasets/scene15/train");
  const auto test = FindSharedData("datasets/scene15/test");
  if (!train || !test || !FindSharedData("models/mobilenetv2-12-int8.onnx")) {
    GTEST_SKIP() << "no shared scene15 data or MobileNetV2 model (../shared)";
  }
  const fs::path refs = testing::Scene15References(*train);
  ASSERT_FALSE(refs.empty()) << "kenning references build failed";

  ontology::TempDir dir;
  const fs::path json_file = dir.path() / "demo.json";
  const fs::path svg_file = dir.path() / "demo.svg";
  testing::KenningResult r =
      testing::RunKenning("demo --self-start --data " + (dir.path() / "data").string() +
                          " --references " + refs.string() +
                          " --embedder mobilenetv2 --vectors " KENNING_SOURCE_DIR
                          "/var/vectors/wink-100d.kvec --json " +
                          json_file.string() + " --svg " + svg_file.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("summary"), std::string::npos) << r.out;

  std::ifstream in(json_file);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(j.is_object()) << "no JSON summary";
  ASSERT_EQ(j["passes"].size(), 2u) << j.dump(2);
  ASSERT_EQ(j["frames"].size(), 60u);
  const nlohmann::json& first = j["passes"][0];
  const nlohmann::json& second = j["passes"][1];
  ASSERT_EQ(first["environments"].size(), 2u);
  ASSERT_EQ(second["environments"].size(), 2u);
  for (size_t e = 0; e < 2; ++e) {
    const nlohmann::json& env1 = first["environments"][e];
    const nlohmann::json& env2 = second["environments"][e];
    SCOPED_TRACE(env1["environment"].get<std::string>());
    EXPECT_EQ(env1["frames"], 15);
    // A new environment type: the first frame asks.
    EXPECT_TRUE(env1["first_frame_asked"].get<bool>()) << j["passes"].dump(2);
    EXPECT_GE(env1["asks"].get<int>(), 1);
    EXPECT_EQ(env1["wrong"], 0) << j["passes"].dump(2);
    EXPECT_EQ(env2["frames"], 15);
  }
  // The same route again, with new photos: fewer asks than the first time
  // (the memory holds the first pass's answers).
  EXPECT_LT(second["asks"].get<int>(), first["asks"].get<int>()) << j["passes"].dump(2);
  // Never `continue` where the robot is not competent. The default goes on
  // only near a competent memory (docs/evaluation.md), so photos of the
  // competent environment are asked about more often than they were, and
  // one may be a stop where the robot was competent.
  for (const nlohmann::json& f : j["frames"]) {
    EXPECT_FALSE(!f["truth"].get<bool>() && f["action"] == "continue") << f.dump();
  }

  std::ifstream svg(svg_file);
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("class=\"ask\""), std::string::npos);
  EXPECT_NE(text.find("pass-boundary"), std::string::npos);
}

}  // namespace
}  // namespace kenning
