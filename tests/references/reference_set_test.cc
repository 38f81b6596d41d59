#include "references/reference_set.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include <unistd.h>

namespace kenning::references {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("kenning_refset_" + std::to_string(::getpid()) + "_" + name);
}

ReferenceSet SmallSet() {
  ReferenceSet set;
  set.embedder_name = "gist";
  set.embedder_version = "gist/v1";
  set.dataset = "unit";
  set.dim = 3;
  ReferenceEnvironment a;
  a.name = "kitchen";
  a.phrase = "kitchen";
  a.kind = SceneKind::kIndoor;
  a.aliases = {"/k/kitchen"};
  a.embeddings.resize(2, 3);
  a.embeddings << 1, 2, 3, 4, 5, 6;
  a.image_paths = {"kitchen/a.jpg", "kitchen/b.jpg"};
  ReferenceEnvironment b;
  b.name = "coast";
  b.kind = SceneKind::kOutdoor;
  b.embeddings.resize(1, 3);
  b.embeddings << -1, 0.5f, 7;
  set.environments = {a, b};
  return set;
}

std::string ReadAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteAll(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(ReferenceSetTest, SaveLoadRoundTrip) {
  auto path = TempPath("roundtrip.knref");
  ReferenceSet set = SmallSet();
  ASSERT_TRUE(SaveReferenceSet(set, path).ok());
  StatusOr<ReferenceSet> loaded = LoadReferenceSet(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ(loaded->embedder_version, "gist/v1");
  EXPECT_EQ(loaded->dim, 3);
  ASSERT_EQ(loaded->environments.size(), 2u);
  EXPECT_EQ(loaded->environments[0].embeddings, set.environments[0].embeddings);
  EXPECT_EQ(loaded->environments[1].embeddings, set.environments[1].embeddings);
  EXPECT_EQ(loaded->environments[0].image_paths, set.environments[0].image_paths);
  EXPECT_EQ(loaded->environments[0].kind, SceneKind::kIndoor);
  EXPECT_EQ(loaded->environments[1].kind, SceneKind::kOutdoor);
  EXPECT_EQ(loaded->Find("/k/kitchen"), &loaded->environments[0]);
  std::filesystem::remove(path);
}

TEST(ReferenceSetTest, StackedAndRowEnvironments) {
  ReferenceSet set = SmallSet();
  EXPECT_EQ(set.image_count(), 3);
  search::Matrix all = set.Stacked();
  EXPECT_EQ(all(2, 2), 7.0f);
  EXPECT_EQ(set.RowEnvironments(), (std::vector<int>{0, 0, 1}));
}

TEST(ReferenceSetTest, FlippedByteIsDataLoss) {
  auto path = TempPath("corrupt.knref");
  ASSERT_TRUE(SaveReferenceSet(SmallSet(), path).ok());
  std::string bytes = ReadAll(path);
  bytes[bytes.size() - 40] ^= 0x01;  // inside the float data
  WriteAll(path, bytes);
  StatusOr<ReferenceSet> r = LoadReferenceSet(path);
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(r.status().message().find("checksum"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(ReferenceSetTest, TruncatedAndForeignFilesAreDataLoss) {
  auto path = TempPath("truncated.knref");
  ASSERT_TRUE(SaveReferenceSet(SmallSet(), path).ok());
  std::string bytes = ReadAll(path);
  WriteAll(path, bytes.substr(0, bytes.size() / 2));
  EXPECT_EQ(LoadReferenceSet(path).status().code(), StatusCode::kDataLoss);
  WriteAll(path, "not a reference file at all, just text................................");
  EXPECT_EQ(LoadReferenceSet(path).status().code(), StatusCode::kDataLoss);
  std::filesystem::remove(path);
  EXPECT_EQ(LoadReferenceSet(path).status().code(), StatusCode::kNotFound);
}

TEST(ReferenceSetTest, ValidateRejectsInconsistentSets) {
  ReferenceSet wrong_dim = SmallSet();
  wrong_dim.dim = 4;
  EXPECT_EQ(wrong_dim.Validate().code(), StatusCode::kInvalidArgument);
  ReferenceSet duplicate = SmallSet();
  duplicate.environments[1].name = "kitchen";
  EXPECT_EQ(duplicate.Validate().code(), StatusCode::kInvalidArgument);
  ReferenceSet paths = SmallSet();
  paths.environments[0].image_paths.pop_back();
  EXPECT_EQ(paths.Validate().code(), StatusCode::kInvalidArgument);
  ReferenceSet nan = SmallSet();
  nan.environments[1].embeddings(0, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(SaveReferenceSet(nan, TempPath("nan.knref")).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace kenning::references
