#include "references/reference_places365.h"

#include <gtest/gtest.h>

#include <map>

#include "base/paths.h"

namespace kenning::references {
namespace {

TEST(ReferencePlaces365Test, TagsAllScene15Classes) {
  auto folder = FindSharedData("places365");
  if (!folder) GTEST_SKIP() << "needs places365/ under " << SharedDataPath();
  StatusOr<Places365Labels> labels = Places365Labels::LoadFolder(*folder);
  ASSERT_TRUE(labels.ok()) << labels.status().ToString();
  EXPECT_EQ(labels->categories().size(), 365u);
  // Indoor scene15 classes: bedroom, kitchen, livingroom, office, store; the
  // other ten are outdoor scenes.
  const std::map<std::string, std::pair<std::string, SceneKind>> expected = {
      {"bedroom", {"/b/bedroom", SceneKind::kIndoor}},
      {"coast", {"/c/coast", SceneKind::kOutdoor}},
      {"forest", {"/f/forest/broadleaf", SceneKind::kOutdoor}},
      {"highway", {"/h/highway", SceneKind::kOutdoor}},
      {"industrial", {"/i/industrial_area", SceneKind::kOutdoor}},
      {"insidecity", {"/d/downtown", SceneKind::kOutdoor}},
      {"kitchen", {"/k/kitchen", SceneKind::kIndoor}},
      {"livingroom", {"/l/living_room", SceneKind::kIndoor}},
      {"mountain", {"/m/mountain", SceneKind::kOutdoor}},
      {"office", {"/o/office", SceneKind::kIndoor}},
      {"opencountry", {"/f/field/wild", SceneKind::kOutdoor}},
      {"store", {"/g/general_store/indoor", SceneKind::kIndoor}},
      {"street", {"/s/street", SceneKind::kOutdoor}},
      {"suburb", {"/r/residential_neighborhood", SceneKind::kOutdoor}},
      {"tallbuilding", {"/s/skyscraper", SceneKind::kOutdoor}},
  };
  for (const auto& [name, want] : expected) {
    const Places365Category* c = labels->Match(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_EQ(c->path, want.first) << name;
    EXPECT_EQ(c->kind, want.second) << name;
  }
  EXPECT_EQ(labels->Match("moon_base"), nullptr);
}

TEST(ReferencePlaces365Test, TagSetsPhraseKindAndAlias) {
  auto folder = FindSharedData("places365");
  if (!folder) GTEST_SKIP() << "needs places365/ under " << SharedDataPath();
  Places365Labels labels = *Places365Labels::LoadFolder(*folder);
  ReferenceSet set;
  set.dim = 1;
  for (const char* n : {"livingroom", "forest", "insidecity", "moon_base"}) {
    ReferenceEnvironment e;
    e.name = n;
    e.phrase = DefaultPhrase(n);
    e.embeddings = search::Matrix::Zero(1, 1);
    set.environments.push_back(e);
  }
  EXPECT_EQ(labels.Tag(set), 3);
  EXPECT_EQ(set.environments[0].phrase, "living room");
  EXPECT_EQ(set.environments[1].phrase, "forest");
  EXPECT_EQ(set.environments[2].phrase, "inside city");
  EXPECT_EQ(set.environments[3].phrase, "moon base");
  EXPECT_EQ(set.environments[3].kind, SceneKind::kUnknown);
  EXPECT_EQ(set.environments[0].aliases, std::vector<std::string>{"/l/living_room"});
}

TEST(ReferencePlaces365Test, MissingFilesAreNotFound) {
  EXPECT_EQ(Places365Labels::LoadFolder("/nonexistent").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace kenning::references
