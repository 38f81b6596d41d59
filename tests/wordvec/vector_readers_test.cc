#include "wordvec/vector_readers.h"

#include "base/sha256.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/wordvec/vector_test_fixture.h"
#include "wordvec/word_vectors.h"

namespace kenning::wordvec {
namespace {

using testing::FixturePath;
using testing::kFixtureCount;
using testing::kFixtureWords;

struct FormatCase {
  const char* file;
  VectorFormat format;
};

class VectorReadersTest : public ::testing::TestWithParam<FormatCase> {};

TEST_P(VectorReadersTest, LoadsTheFixtureToTheHandWrittenNumbers) {
  StatusOr<WordVectors> vectors =
      WordVectors::Load(FixturePath(GetParam().file), GetParam().format);
  ASSERT_TRUE(vectors.ok()) << vectors.status().ToString();
  ASSERT_EQ(vectors->size(), kFixtureCount);
  ASSERT_EQ(vectors->dim(), 4u);
  for (size_t i = 0; i < kFixtureCount; ++i) {
    EXPECT_EQ(vectors->word(i), kFixtureWords[i].word);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(vectors->vector(i)[j], kFixtureWords[i].vector[j]);
  }
  // Norms worked out by hand: woods = sqrt(2), livingroom = sqrt(0.0625 + 0.25).
  EXPECT_FLOAT_EQ(vectors->norm(1), 2.0f);
  EXPECT_FLOAT_EQ(vectors->norm(3), std::sqrt(2.0f));
  EXPECT_FLOAT_EQ(vectors->norm(4), 5.0f);
  EXPECT_FLOAT_EQ(vectors->norm(9), std::sqrt(0.3125f));
  EXPECT_FLOAT_EQ(vectors->norm(11), 0.5f);
}

TEST_P(VectorReadersTest, GivesTheSameLookupsInEveryFormat) {
  StatusOr<WordVectors> vectors =
      WordVectors::Load(FixturePath(GetParam().file), GetParam().format);
  ASSERT_TRUE(vectors.ok()) << vectors.status().ToString();
  for (size_t i = 0; i < kFixtureCount; ++i) {
    EXPECT_EQ(vectors->FindExact(kFixtureWords[i].word), i) << kFixtureWords[i].word;
  }
  EXPECT_EQ(vectors->Find("FOREST").value(), 1u);  // lower-cased
  EXPECT_EQ(vectors->Find("Forest").value(), 7u);  // exact first
  EXPECT_EQ(vectors->Find("caf\xc3\xa9").value(), 11u);
  EXPECT_EQ(vectors->Find("mountain").status().code(), StatusCode::kNotFound);
}

TEST_P(VectorReadersTest, RecordsTheSourceFormatAndChecksum) {
  StatusOr<WordVectors> vectors = WordVectors::Load(FixturePath(GetParam().file));
  ASSERT_TRUE(vectors.ok()) << vectors.status().ToString();
  VectorFormat expected = GetParam().format;
  EXPECT_EQ(vectors->info().source_format, VectorFormatName(expected));
  EXPECT_EQ(vectors->info().source_file, GetParam().file);
  StatusOr<std::string> sha = Sha256File(FixturePath(GetParam().file));
  ASSERT_TRUE(sha.ok());
  EXPECT_EQ(vectors->info().source_sha256, *sha);
}

TEST_P(VectorReadersTest, DetectsTheFormat) {
  StatusOr<VectorFormat> format = DetectVectorFormat(FixturePath(GetParam().file));
  ASSERT_TRUE(format.ok()) << format.status().ToString();
  EXPECT_EQ(*format, GetParam().format);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, VectorReadersTest,
                         ::testing::Values(FormatCase{"small.glove.txt", VectorFormat::kGlove},
                                           FormatCase{"small.w2v.txt", VectorFormat::kWord2VecText},
                                           FormatCase{"small.vec", VectorFormat::kFastText},
                                           FormatCase{"small.w2v.bin",
                                                      VectorFormat::kWord2VecBinary},
                                           FormatCase{"small.wink.json", VectorFormat::kWinkJson}),
                         [](const auto& info) {
                           std::string name(VectorFormatName(info.param.format));
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

TEST(VectorFormatTest, NamesRoundTrip) {
  for (const char* name :
       {"auto", "kvec", "word2vec-bin", "word2vec-text", "glove", "fasttext", "wink-json"}) {
    StatusOr<VectorFormat> f = ParseVectorFormat(name);
    ASSERT_TRUE(f.ok()) << name;
    EXPECT_EQ(VectorFormatName(*f), name);
  }
  Status bad = ParseVectorFormat("word2vec").status();
  EXPECT_EQ(bad.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.message().find("word2vec-bin"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace kenning::wordvec
