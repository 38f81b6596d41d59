// `kenning replay` on recordings made here: a 2 s video written with
// OpenCV's VideoWriter (MJPEG in AVI, 10 frames/s: a kitchen photo for 1 s,
// then a forest photo for 1 s) and a folder of images, replayed against a
// kenning started in the process. Nobody answers, so the first frame of each
// place raises a prompt and the frames after it join that prompt.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "base/paths.h"
#include "tests/cli/scene15_references.h"
#include "tests/kenning_binary.h"
#include "tests/ontology/temp_dir.h"

namespace kenning {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

cv::Mat Photo(const fs::path& test, const std::string& cls) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(test / cls)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  cv::Mat grey = cv::imread(files.front().string(), cv::IMREAD_COLOR);
  cv::Mat sized;
  cv::resize(grey, sized, cv::Size(256, 256));
  return sized;
}

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class ReplayCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(testing::KenningBinary())) GTEST_SKIP() << "build kenning first";
    const auto train = FindSharedData("datasets/scene15/train");
    const auto test = FindSharedData("datasets/scene15/test");
    if (!train || !test || !FindSharedData("models/mobilenetv2-12-int8.onnx")) {
      GTEST_SKIP() << "no shared scene15 data or MobileNetV2 model (../shared)";
    }
    refs_ = testing::Scene15References(*train);
    ASSERT_FALSE(refs_.empty()) << "kenning references build failed";
    test_ = *test;
  }

  // kenning replay INPUT --self-start ... ARGS; the exit code and output.
  testing::KenningResult Replay(const fs::path& input, const std::string& args) {
    return testing::RunKenning(
        "replay " + input.string() + " --self-start --references " + refs_.string() +
            " --embedder mobilenetv2 --vectors " KENNING_SOURCE_DIR "/var/vectors/wink-100d.kvec " +
            args,
        /*with_stderr=*/true);
  }

  json ReadJson(const fs::path& file) {
    std::ifstream in(file);
    return json::parse(in, nullptr, /*allow_exceptions=*/false);
  }

  fs::path refs_, test_;
  ontology::TempDir dir_;
};

TEST_F(ReplayCommandTest, AVideoIsSampledAtTheFrameRateAndEachPlaceAsksOnce) {
  const fs::path video = dir_.path() / "drive.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                           cv::Size(256, 256));
    ASSERT_TRUE(writer.isOpened()) << "OpenCV cannot write MJPEG AVI here";
    const cv::Mat kitchen = Photo(test_, "kitchen"), forest = Photo(test_, "forest");
    for (int i = 0; i < 10; ++i) writer.write(kitchen);
    for (int i = 0; i < 10; ++i) writer.write(forest);
  }
  const fs::path out = dir_.path() / "replay.json", csv = dir_.path() / "replay.csv",
                 svg = dir_.path() / "replay.svg";
  testing::KenningResult r = Replay(video, "--fps 10 --json " + out.string() + " --csv " +
                                               csv.string() + " --svg " + svg.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json j = ReadJson(out);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j["robot"], "replay");
  EXPECT_EQ(j["session"], "drive.avi");
  const json& frames = j["frames"];
  ASSERT_EQ(frames.size(), 20u) << "2 s at 10 frames/s";
  for (size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(frames[i].dump());
    EXPECT_EQ(frames[i]["source_frame"], i);
    EXPECT_NEAR(frames[i]["time_s"].get<double>(), 0.1 * static_cast<double>(i), 1e-9);
    // Nobody answers: every frame is asked about.
    EXPECT_EQ(frames[i]["action"], "ask_human");
  }
  // The empty memory knows nothing (P(known) 0 by definition): the first
  // frame raises a prompt, the same view joins it, the forest raises another.
  EXPECT_EQ(frames[0]["p_known"], 0.0);
  EXPECT_TRUE(frames[0]["new_prompt"].get<bool>());
  EXPECT_TRUE(frames[10]["new_prompt"].get<bool>());
  EXPECT_NE(frames[10]["prompt_id"], frames[0]["prompt_id"]);
  for (size_t i : {1, 5, 9}) EXPECT_EQ(frames[i]["prompt_id"], frames[0]["prompt_id"]) << i;
  for (size_t i : {11, 15, 19}) EXPECT_EQ(frames[i]["prompt_id"], frames[10]["prompt_id"]) << i;
  EXPECT_EQ(j["summary"]["prompts_raised"], 2);
  EXPECT_EQ(j["summary"]["action_changes"], 0);

  // The CSV: a header and one row per frame, in order.
  std::istringstream lines(ReadAll(csv));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("frame,time_s,source_frame,name,action", 0), 0u) << line;
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(line.rfind(std::to_string(rows) + ",", 0), 0u) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 20);
  const std::string plot = ReadAll(svg);
  EXPECT_NE(plot.find("<svg"), std::string::npos);
  EXPECT_NE(plot.find("class=\"ask\""), std::string::npos);

  // At 5 frames/s every second frame is taken: 0, 2, ..., 18.
  const fs::path half = dir_.path() / "half.json";
  ASSERT_EQ(Replay(video, "--fps 5 --json " + half.string()).exit_code, 0);
  const json h = ReadJson(half);
  ASSERT_EQ(h["frames"].size(), 10u);
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(h["frames"][i]["source_frame"], 2 * i);
    EXPECT_NEAR(h["frames"][i]["time_s"].get<double>(), 0.2 * static_cast<double>(i), 1e-9);
  }
}

TEST_F(ReplayCommandTest, AFolderIsReplayedInFileNameOrder) {
  const fs::path folder = dir_.path() / "frames";
  fs::create_directories(folder);
  const cv::Mat kitchen = Photo(test_, "kitchen");
  for (const char* name : {"c.png", "a.png", "b.jpg"}) {
    ASSERT_TRUE(cv::imwrite((folder / name).string(), kitchen));
  }
  std::ofstream(folder / "notes.txt") << "not an image";
  const fs::path out = dir_.path() / "folder.json";
  testing::KenningResult r = Replay(folder, "--fps 2 --json " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json j = ReadJson(out);
  ASSERT_EQ(j["frames"].size(), 3u) << j.dump();
  EXPECT_EQ(j["frames"][0]["name"], "a.png");
  EXPECT_EQ(j["frames"][1]["name"], "b.jpg");
  EXPECT_EQ(j["frames"][2]["name"], "c.png");
  EXPECT_EQ(j["frames"][2]["time_s"], 1.0) << "the third image at 2 frames/s";
}

TEST_F(ReplayCommandTest, ARecordingThatCannotBeReadIsNamed) {
  testing::KenningResult missing = Replay(dir_.path() / "none.mp4", "");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.out.find("no recording at"), std::string::npos) << missing.out;

  fs::create_directories(dir_.path() / "empty");
  testing::KenningResult empty = Replay(dir_.path() / "empty", "");
  EXPECT_NE(empty.exit_code, 0);
  EXPECT_NE(empty.out.find("holds no .jpg"), std::string::npos) << empty.out;

  std::ofstream(dir_.path() / "fake.mp4") << "this is not a video";
  testing::KenningResult fake = Replay(dir_.path() / "fake.mp4", "");
  EXPECT_NE(fake.exit_code, 0);
  EXPECT_NE(fake.out.find("cannot be opened as a video"), std::string::npos) << fake.out;

  testing::KenningResult rate = Replay(dir_.path() / "empty", "--fps 0");
  EXPECT_NE(rate.exit_code, 0);
  EXPECT_NE(rate.out.find("frame rate"), std::string::npos) << rate.out;
}

}  // namespace
}  // namespace kenning
