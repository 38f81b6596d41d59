#include "wordvec/phrase_embedder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/wordvec/vector_test_fixture.h"
#include "wordvec/vector_file_writer.h"

namespace kenning::wordvec {
namespace {

WordVectors LoadFixture() { return testing::LoadFixture("small.glove.txt"); }

// A vocabulary of `words` in rank order, each a distinct unit vector.
WordVectors Vocabulary(std::initializer_list<const char*> words) {
  auto w = VectorFileWriter::CreateInMemory("vocabulary");
  EXPECT_TRUE(w->SetDimension(static_cast<uint32_t>(words.size())).ok());
  std::vector<float> row(words.size());
  size_t i = 0;
  for (const char* word : words) {
    std::fill(row.begin(), row.end(), 0.0f);
    row[i++] = 1.0f;
    EXPECT_TRUE(w->Append(word, row.data()).ok());
  }
  EXPECT_TRUE(w->Finish({}).ok());
  return std::move(WordVectors::FromImage(w->TakeImage(), "vocabulary")).value();
}

std::vector<std::string> UsedWords(const PhraseEmbedding& p, const WordVectors& v) {
  std::vector<std::string> out;
  for (const PhraseWord& w : p.used) out.emplace_back(v.word(w.index));
  return out;
}

using Words = std::vector<std::string>;

TEST(PhraseEmbedderTest, TokenizesOnSpacesUnderscoresDashesAndSlashes) {
  EXPECT_EQ(PhraseEmbedder::Tokenize("computer desk"), (Words{"computer", "desk"}));
  EXPECT_EQ(PhraseEmbedder::Tokenize("living_room"), (Words{"living", "room"}));
  EXPECT_EQ(PhraseEmbedder::Tokenize(" nature-environments  "), (Words{"nature", "environments"}));
  // Places365 names: the leading letter folder is not a word.
  EXPECT_EQ(PhraseEmbedder::Tokenize("/f/forest/broadleaf"), (Words{"forest", "broadleaf"}));
  EXPECT_EQ(PhraseEmbedder::Tokenize("/a/apartment_building/outdoor"),
            (Words{"apartment", "building", "outdoor"}));
  EXPECT_TRUE(PhraseEmbedder::Tokenize(" _/- ").empty());
}

TEST(PhraseEmbedderTest, AveragesUnitVectorsAndNormalises) {
  WordVectors v = LoadFixture();
  PhraseEmbedder embedder(v);
  StatusOr<PhraseEmbedding> p = embedder.Embed("living room");
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(UsedWords(*p, v), (Words{"living", "room"}));
  // unit(living) = (0.6, 0, 0.8, 0), unit(room) = (0, 0, 0, 1); mean (0.3, 0, 0.4, 0.5)
  // has norm sqrt(0.5).
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(p->vector[0], 0.3 / s, 1e-6);
  EXPECT_NEAR(p->vector[1], 0.0, 1e-6);
  EXPECT_NEAR(p->vector[2], 0.4 / s, 1e-6);
  EXPECT_NEAR(p->vector[3], 0.5 / s, 1e-6);
  EXPECT_NEAR(p->vector.norm(), 1.0, 1e-6);
  EXPECT_EQ(p->word_indices, (std::vector<size_t>{4, 2}));
}

TEST(PhraseEmbedderTest, DropsFillersAndReportsUnknownWords) {
  WordVectors v = LoadFixture();
  PhraseEmbedder embedder(v);
  StatusOr<PhraseEmbedding> p = embedder.Embed("the Forest area xyzzy");
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(UsedWords(*p, v), (Words{"Forest"}));  // exact case first
  EXPECT_EQ(p->dropped, (Words{"the", "area"}));
  EXPECT_EQ(p->unknown, (Words{"xyzzy"}));
  EXPECT_NEAR(p->vector[3], -1.0, 1e-6);  // Forest = (0, 0, 0, -2)
  EXPECT_EQ(DescribeWords(*p, v), "Forest; unknown: xyzzy; dropped: the, area");

  PhraseOptions keep_the;
  keep_the.fillers = {"area"};
  p = PhraseEmbedder(v, keep_the).Embed("the area");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(UsedWords(*p, v), (Words{"the"}));
}

TEST(PhraseEmbedderTest, NoKnownWordIsAnErrorNotAZeroVector) {
  WordVectors v = LoadFixture();
  PhraseEmbedder embedder(v);
  Status s = embedder.Embed("xyzzy plugh").status();
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_NE(s.message().find("unknown: xyzzy, plugh"), std::string::npos) << s.message();
  s = embedder.Embed("the scenes of an area").status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("only filler words"), std::string::npos) << s.message();
  EXPECT_EQ(embedder.Embed(" / ").status().code(), StatusCode::kInvalidArgument);
}

TEST(PhraseEmbedderTest, SplitsUnknownGluedCompounds) {
  WordVectors v = LoadFixture();
  StatusOr<PhraseEmbedding> p = PhraseEmbedder(v).Embed("insidecity");
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(UsedWords(*p, v), (Words{"inside", "city"}));
  // mean of (-1, 0, 0, 0) and (0.5, 0.5, 0.5, 0.5) = (-0.25, 0.25, 0.25, 0.25), norm 0.5.
  EXPECT_NEAR(p->vector[0], -0.5, 1e-6);
  EXPECT_NEAR(p->vector[3], 0.5, 1e-6);
  EXPECT_EQ(DescribeWords(*p, v), "inside + city (from insidecity)");
}

TEST(PhraseEmbedderTest, SplitsAKnownCompoundOnlyWhenMuchRarerThanItsPieces) {
  WordVectors v = LoadFixture();
  // livingroom is rank 9, living 4, room 2.
  PhraseOptions options;
  options.min_split_rank = 0;
  options.split_rank_ratio = 2;  // 9 > 2 * 4: split
  StatusOr<PhraseEmbedding> p = PhraseEmbedder(v, options).Embed("livingroom");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(UsedWords(*p, v), (Words{"living", "room"}));
  options.split_rank_ratio = 3;  // 9 < 3 * 4: keep the word
  p = PhraseEmbedder(v, options).Embed("livingroom");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(UsedWords(*p, v), (Words{"livingroom"}));
  // The defaults never split a word among the 20,000 most frequent.
  p = PhraseEmbedder(v).Embed("livingroom");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(UsedWords(*p, v), (Words{"livingroom"}));
}

TEST(PhraseEmbedderTest, CompoundSplitPrefersFewestThenMostFrequentPieces) {
  WordVectors v = Vocabulary({"sun", "setting", "sunset", "ting", "bed", "room", "set", "bedroom"});
  PhraseEmbedder embedder(v);
  auto split = [&](const char* token) {
    Words out;
    for (size_t i : embedder.SplitCompound(token)) out.emplace_back(v.word(i));
    return out;
  };
  EXPECT_EQ(split("bedroomset"), (Words{"bedroom", "set"}));  // not bed + room + set
  EXPECT_EQ(split("sunsetting"), (Words{"sun", "setting"}));  // rarest piece rank 1, not 3
  EXPECT_EQ(split("BedRoom"), (Words{"bed", "room"}));        // pieces are looked up lower-case
  EXPECT_TRUE(split("sunx").empty());                         // "x" is no word
  PhraseOptions options;
  options.max_piece_rank = 2;  // only "sun" and "setting" may be pieces
  EXPECT_TRUE(PhraseEmbedder(v, options).SplitCompound("bedroomset").empty());
  EXPECT_EQ(PhraseEmbedder(v, options).SplitCompound("sunsetting").size(), 2u);
}

}  // namespace
}  // namespace kenning::wordvec
