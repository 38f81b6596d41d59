#include "references/reference_builder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "search/calibration.h"
#include "vision/gist_embedder.h"

namespace kenning::references {
namespace {

class ReferenceBuilderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("kenning_builder_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }

  void WriteImage(const std::string& relative, uint64_t seed) {
    std::filesystem::create_directories((root_ / relative).parent_path());
    cv::Mat img(96, 128, CV_8UC3);
    cv::RNG(seed).fill(img, cv::RNG::UNIFORM, 0, 256);
    ASSERT_TRUE(cv::imwrite((root_ / relative).string(), img));
  }

  std::filesystem::path root_;
};

TEST_F(ReferenceBuilderTest, EmbedsEveryImageInSortedOrderWithTwoThreads) {
  WriteImage("b_env/2.png", 1);
  WriteImage("b_env/1.png", 2);
  WriteImage("a_env/x.jpg", 3);
  WriteImage("a_env/notes.txt.png", 4);
  std::ofstream(root_ / "a_env/notes.txt") << "not an image";
  std::filesystem::create_directories(root_ / "empty_env");
  vision::GistEmbedder gist;
  ReferenceBuildOptions options;
  options.threads = 2;
  options.progress = false;
  StatusOr<ReferenceSet> set = BuildReferenceSet(root_, gist, options);
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  ASSERT_EQ(set->environments.size(), 2u);  // the empty folder is skipped
  EXPECT_EQ(set->environments[0].name, "a_env");
  EXPECT_EQ(set->environments[0].image_paths,
            (std::vector<std::string>{"a_env/notes.txt.png", "a_env/x.jpg"}));
  EXPECT_EQ(set->environments[1].image_paths,
            (std::vector<std::string>{"b_env/1.png", "b_env/2.png"}));
  EXPECT_EQ(set->dim, gist.dim());
  EXPECT_EQ(set->embedder_version, gist.version());
  // Row order follows the paths, whatever thread embedded them.
  cv::Mat first = cv::imread((root_ / "b_env/1.png").string());
  EXPECT_EQ(set->environments[1].embeddings.row(0).transpose(), *gist.Embed(first));
}

TEST_F(ReferenceBuilderTest, UndecodableImageFailsWithItsPath) {
  WriteImage("env/good.png", 1);
  std::filesystem::create_directories(root_ / "env");
  { std::ofstream(root_ / "env/bad.jpg") << "not a jpeg"; }
  vision::GistEmbedder gist;
  ReferenceBuildOptions options;
  options.progress = false;
  Status s = BuildReferenceSet(root_, gist, options).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("bad.jpg"), std::string::npos) << s.message();
}

TEST_F(ReferenceBuilderTest, OneImageSetBuildsButCannotCalibrate) {
  WriteImage("only/one.png", 1);
  vision::GistEmbedder gist;
  ReferenceBuildOptions options;
  options.progress = false;
  StatusOr<ReferenceSet> set = BuildReferenceSet(root_, gist, options);
  ASSERT_TRUE(set.ok());
  EXPECT_EQ(search::Calibrate(set->Stacked(), {}).status().code(), StatusCode::kFailedPrecondition);
}

TEST_F(ReferenceBuilderTest, MissingOrEmptyFolder) {
  vision::GistEmbedder gist;
  EXPECT_EQ(BuildReferenceSet(root_ / "nope", gist).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(BuildReferenceSet(root_, gist).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace kenning::references
