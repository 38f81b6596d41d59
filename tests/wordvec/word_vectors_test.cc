#include "wordvec/word_vectors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/wordvec/vector_test_fixture.h"
#include "wordvec/vector_file_writer.h"

namespace kenning::wordvec {
namespace {

WordVectors LoadFixture() { return testing::LoadFixture("small.vec"); }

search::Vector Vec(std::initializer_list<float> values) {
  search::Vector v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (float x : values) v[i++] = x;
  return v;
}

TEST(WordVectorsTest, FindPrefersTheExactCaseThenLowerCase) {
  WordVectors v = LoadFixture();
  EXPECT_EQ(v.Find("forest").value(), 1u);
  EXPECT_EQ(v.Find("Forest").value(), 7u);  // its own entry
  EXPECT_EQ(v.Find("FoReSt").value(), 1u);  // folded to "forest"
  EXPECT_EQ(v.Find("WOODS").value(), 3u);
  EXPECT_EQ(v.FindExact("WOODS"), std::nullopt);
}

TEST(WordVectorsTest, OutOfVocabularyIsReportedByName) {
  WordVectors v = LoadFixture();
  Status s = v.Find("Mountain").status();
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_NE(s.message().find("'Mountain' is not in the vocabulary"), std::string::npos);
  EXPECT_NE(s.message().find("also tried 'mountain'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("12 words"), std::string::npos) << s.message();
  EXPECT_EQ(v.Find("").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(v.Find("fores").status().code(), StatusCode::kNotFound);  // no prefix matching
}

TEST(WordVectorsTest, NearestRanksByCosineWithHandComputedValues) {
  WordVectors v = LoadFixture();
  const size_t forest = 1;
  const size_t exclude[] = {forest};
  StatusOr<std::vector<Neighbor>> n = v.Nearest(Vec({0, 2, 0, 0}), 3, exclude);
  ASSERT_TRUE(n.ok()) << n.status().ToString();
  ASSERT_EQ(n->size(), 3u);
  // cos(forest, woods) = 2 / (2 * sqrt 2); nature = 6 / (2 * 5); city = 1 / (2 * 1).
  EXPECT_EQ(v.word((*n)[0].index), "woods");
  EXPECT_NEAR((*n)[0].similarity, 1 / std::sqrt(2.0), 1e-6);
  EXPECT_EQ(v.word((*n)[1].index), "nature");
  EXPECT_NEAR((*n)[1].similarity, 0.6, 1e-6);
  EXPECT_EQ(v.word((*n)[2].index), "city");
  EXPECT_NEAR((*n)[2].similarity, 0.5, 1e-6);
}

TEST(WordVectorsTest, NearestIgnoresScaleAndBreaksTiesByRank) {
  WordVectors v = LoadFixture();
  // Along "room": room (0 0 0 1) and café (0 0 0 0.5) both have cosine 1.
  StatusOr<std::vector<Neighbor>> n = v.Nearest(Vec({0, 0, 0, 7}), 3);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(v.word((*n)[0].index), "room");
  EXPECT_EQ(v.word((*n)[1].index), "caf\xc3\xa9");
  EXPECT_EQ(v.word((*n)[2].index), "nature");  // 4 / 5
  EXPECT_NEAR((*n)[2].similarity, 0.8, 1e-6);
  // The most opposite word is last: Forest (0 0 0 -2) has cosine -1.
  n = v.Nearest(Vec({0, 0, 0, 1}), 100);
  ASSERT_EQ(n->size(), 12u);
  EXPECT_EQ(v.word(n->back().index), "Forest");
  EXPECT_NEAR(n->back().similarity, -1.0, 1e-6);
}

TEST(WordVectorsTest, NearestRejectsBadQueries) {
  WordVectors v = LoadFixture();
  EXPECT_EQ(v.Nearest(Vec({1, 0, 0}), 3).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(v.Nearest(Vec({0, 0, 0, 0}), 3).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(v.Nearest(Vec({NAN, 0, 0, 0}), 3).status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(v.Nearest(Vec({1, 0, 0, 0}), 0)->empty());
}

TEST(WordVectorsTest, NearestScansAcrossBlocks) {
  // 10,000 words in three scan blocks: all point near (-1, 0) except three
  // that lie in different blocks.
  auto w = VectorFileWriter::CreateInMemory("blocks");
  ASSERT_TRUE(w->SetDimension(2).ok());
  for (int i = 0; i < 10000; ++i) {
    float row[] = {-1.0f, 0.01f * static_cast<float>(i % 7)};
    if (i == 100) row[0] = 0.8f, row[1] = 0.6f;
    if (i == 4100) row[0] = 0.6f, row[1] = 0.8f;
    if (i == 9000) row[0] = 0.0f, row[1] = 2.0f;
    ASSERT_TRUE(w->Append("w" + std::to_string(i), row).ok());
  }
  ASSERT_TRUE(w->Finish({}).ok());
  StatusOr<WordVectors> v = WordVectors::FromImage(w->TakeImage(), "blocks");
  ASSERT_TRUE(v.ok());
  StatusOr<std::vector<Neighbor>> n = v->Nearest(Vec({0, 1}), 3);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ((*n)[0].index, 9000u);
  EXPECT_NEAR((*n)[0].similarity, 1.0, 1e-6);
  EXPECT_EQ((*n)[1].index, 4100u);
  EXPECT_NEAR((*n)[1].similarity, 0.8, 1e-6);
  EXPECT_EQ((*n)[2].index, 100u);
  EXPECT_NEAR((*n)[2].similarity, 0.6, 1e-6);
}

}  // namespace
}  // namespace kenning::wordvec
