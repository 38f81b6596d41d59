// The wink-embeddings npm JSON layout: the hand-written fixture and malformed
// variants, each error naming the word or byte offset.

#include "wordvec/wink_json_reader.h"

#include <gtest/gtest.h>

#include <initializer_list>

#include "tests/wordvec/vector_test_fixture.h"
#include "wordvec/word_vectors.h"

namespace kenning::wordvec {
namespace {

using testing::FixturePath;
using testing::ReadFile;
using testing::ScratchDir;

StatusOr<WordVectors> LoadWink(const ScratchDir& dir, const std::string& json) {
  return WordVectors::Load(dir.Write("w.json", json), VectorFormat::kWinkJson);
}

// A 2-dimensional wink file with the given "words" entries and "vectors" members.
std::string Wink(const std::string& words, const std::string& vectors) {
  return R"({"precision":8,"l2NormIndex":2,"wordIndex":3,"dimensions":2,"words":[)" + words +
         R"(],"vectors":{)" + vectors + "}}";
}

void ExpectError(const std::string& json, StatusCode code,
                 std::initializer_list<const char*> fragments) {
  ScratchDir dir;
  StatusOr<WordVectors> vectors = LoadWink(dir, json);
  ASSERT_FALSE(vectors.ok());
  EXPECT_EQ(vectors.status().code(), code) << vectors.status().ToString();
  EXPECT_NE(vectors.status().message().find("w.json"), std::string::npos);
  for (const char* fragment : fragments) {
    EXPECT_NE(vectors.status().message().find(fragment), std::string::npos)
        << "'" << fragment << "' not in: " << vectors.status().message();
  }
}

TEST(WinkJsonReaderTest, ReadsAValidTwoWordFile) {
  ScratchDir dir;
  // norms: |(3,4)| = 5, |(0,-0.5)| = 0.5
  StatusOr<WordVectors> v =
      LoadWink(dir, Wink(R"("b","a")", R"("b":[3,4,5,0],"a":[0,-0.5,0.5,1])"));
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  ASSERT_EQ(v->size(), 2u);
  EXPECT_EQ(v->word(0), "b");
  EXPECT_EQ(v->word(1), "a");
  EXPECT_EQ(v->vector(1)[1], -0.5f);
  EXPECT_EQ(v->norm(0), 5.0f);
}

TEST(WinkJsonReaderTest, KeepsTheOrderOfWordsWhenVectorsComeInAnotherOrder) {
  ScratchDir dir;
  StatusOr<WordVectors> v = LoadWink(dir, Wink(R"("x","y")", R"("y":[0,1,1,1],"x":[1,0,1,0])"));
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->word(0), "x");
  EXPECT_EQ(v->vector(0)[0], 1.0f);
  EXPECT_EQ(v->vector(1)[1], 1.0f);
}

TEST(WinkJsonReaderTest, WordsNamedLikeTheKeysAndEscapes) {
  ScratchDir dir;
  // "\ud83c\udf32" is U+1F332 (evergreen tree) = F0 9F 8C B2 in UTF-8.
  std::string json = Wink(R"("vectors","words","a\"b\\c","\ud83c\udf32")",
                          R"("vectors":[1,0,1,0],"words":[0,1,1,1],"a\"b\\c":[1,0,1,2],)"
                          R"("\ud83c\udf32":[0,2,2,3])");
  StatusOr<WordVectors> v = LoadWink(dir, json);
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->word(0), "vectors");
  EXPECT_EQ(v->word(1), "words");
  EXPECT_EQ(v->word(2), "a\"b\\c");
  EXPECT_EQ(v->word(3), "\xF0\x9F\x8C\xB2");
}

TEST(WinkJsonReaderTest, AcceptsVectorsBeforeWordsInIndexOrder) {
  ScratchDir dir;
  StatusOr<WordVectors> v = LoadWink(
      dir, R"({"vectors":{"p":[1,0,1,0],"q":[0,1,1,1]},"dimensions":2,"words":["p","q"]})");
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->word(1), "q");
  ExpectError(R"({"vectors":{"p":[1,0,1,1]},"words":["p"]})", StatusCode::kInvalidArgument,
              {"index of 'p' is 1 but its position in \"vectors\" is 0"});
  ExpectError(R"({"vectors":{"p":[1,0,1,0]},"words":["q"]})", StatusCode::kInvalidArgument,
              {"'q' differs from the vector with that index"});
}

TEST(WinkJsonReaderTest, TruncatedFileIsDataLossWithOffset) {
  std::string full = ReadFile(FixturePath("small.wink.json"));
  for (size_t cut : {size_t{10}, full.size() / 2, full.size() - 3}) {
    ExpectError(full.substr(0, cut), StatusCode::kDataLoss, {"byte offset", "truncated"});
  }
}

TEST(WinkJsonReaderTest, WrongDimensionCountNamesTheWord) {
  ExpectError(Wink(R"("a","b")", R"("a":[1,0,1,0],"b":[1,1,1])"), StatusCode::kInvalidArgument,
              {"vector of 'b' has 3 values; expected 4 (2 dimensions, then l2norm and index)"});
  ExpectError(Wink(R"("a")", R"("a":[1,0,0,1,0])"), StatusCode::kInvalidArgument,
              {"vector of 'a' has more than 4 values"});
}

TEST(WinkJsonReaderTest, NonNumericValueNamesTheWordAndElement) {
  ExpectError(Wink(R"("a")", R"("a":[1,"x",1,0])"), StatusCode::kInvalidArgument,
              {"element 1 of the vector of 'a' is not a number"});
  ExpectError(Wink(R"("a")", R"("a":[1,NaN,1,0])"), StatusCode::kInvalidArgument,
              {"byte offset", "expected a JSON value"});
  ExpectError(Wink(R"("a")", R"("a":[1,01,1,0])"), StatusCode::kInvalidArgument,
              {"expected ',' or ']'"});
}

TEST(WinkJsonReaderTest, OverflowingValueIsRejectedAsInfinite) {
  ExpectError(Wink(R"("a")", R"("a":[1,1e999,1,0])"), StatusCode::kInvalidArgument,
              {"'a'", "infinite"});
}

// Finite values, a matching l2norm, but a length beyond the largest float
// (3.40e38): sqrt(2) · 3e38 = 4.24e38.
TEST(WinkJsonReaderTest, AVectorLongerThanTheLargestFloatIsRejected) {
  ExpectError(Wink(R"("a","b")", R"("a":[1,0,1,0],"b":[3e38,3e38,4.2426407e38,1])"),
              StatusCode::kInvalidArgument, {"'b'", "length 4.24e+38", "largest float"});
}

TEST(WinkJsonReaderTest, DuplicateWordsAreErrors) {
  ExpectError(Wink(R"("a","b","a")", R"("a":[1,0,1,0])"), StatusCode::kInvalidArgument,
              {"word 2 of \"words\"", "duplicate word 'a'"});
  ExpectError(Wink(R"("a")", R"("a":[1,0,1,0],"a":[1,0,1,0])"), StatusCode::kInvalidArgument,
              {"duplicate vector for word 'a'"});
}

TEST(WinkJsonReaderTest, IndexAndNormMustMatch) {
  ExpectError(Wink(R"("a","b")", R"("a":[1,0,1,1],"b":[1,0,1,0])"), StatusCode::kInvalidArgument,
              {"index of 'a' is 1 but its position in \"words\" is 0"});
  ExpectError(Wink(R"("a")", R"("a":[3,4,4.9,0])"), StatusCode::kInvalidArgument,
              {"l2norm of 'a' is 4.9 but its values have norm 5"});
  ExpectError(Wink(R"("a")", R"("a":[3,4,5,0.5])"), StatusCode::kInvalidArgument,
              {"index of 'a' (0.5) is not a non-negative integer"});
}

TEST(WinkJsonReaderTest, WordsAndVectorsMustCorrespond) {
  ExpectError(Wink(R"("a")", R"("a":[1,0,1,0],"z":[1,0,1,1])"), StatusCode::kInvalidArgument,
              {"'z' has a vector but is not in \"words\""});
  ExpectError(Wink(R"("a","b")", R"("a":[1,0,1,0])"), StatusCode::kInvalidArgument,
              {"1 words of \"words\" have no entry in \"vectors\" (the first is 'b')"});
  ExpectError(R"({"size":3,"dimensions":2,"words":["a"],"vectors":{"a":[1,0,1,0]}})",
              StatusCode::kInvalidArgument, {"\"size\" is 3 but there are 1 words"});
  ExpectError(R"({"dimensions":2,"words":["a"]})", StatusCode::kInvalidArgument,
              {"no \"vectors\" key"});
}

TEST(WinkJsonReaderTest, RejectsMalformedJson) {
  ExpectError(R"([1,2])", StatusCode::kInvalidArgument, {"expected a JSON object"});
  ExpectError(Wink(R"("a")", R"("a":[1,0,1,0])") + "x", StatusCode::kInvalidArgument,
              {"expected the end of the file"});
  ExpectError(R"({"words":["a\q"]})", StatusCode::kInvalidArgument, {"invalid escape"});
  ExpectError(R"({"words":["\udc00"]})", StatusCode::kInvalidArgument, {"lone low surrogate"});
  ExpectError(R"({"words" ["a"]})", StatusCode::kInvalidArgument, {"byte offset 9", "':'"});
  ExpectError(R"({"x":1,"x":2})", StatusCode::kInvalidArgument, {"duplicate top-level key"});
  std::string deep = R"({"x":)" + std::string(100, '[') + std::string(100, ']') + "}";
  ExpectError(deep, StatusCode::kInvalidArgument, {"nested deeper than 64"});
}

TEST(WinkJsonReaderTest, SkipsUnknownKeysAndRecordsThem) {
  ScratchDir dir;
  std::string json = R"({"note":{"a":[1,{"b":null}],"c":true},"dimensions":2,"words":["a"],)"
                     R"("vectors":{"a":[1,0,1,0]},"unkVector":[0,0,-1]})";
  StatusOr<WordVectors> v = LoadWink(dir, json);
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_NE(v->info().metadata_json.find(R"("skipped_keys":["note","unkVector"])"),
            std::string::npos)
      << v->info().metadata_json;
}

TEST(WinkJsonReaderTest, RecordsAnUnknownKeyThatIsNotUtf8) {
  // The key's bytes are not valid UTF-8: the metadata gets U+FFFD instead of
  // the reader throwing json::type_error (found by vector_readers_fuzz).
  ScratchDir dir;
  std::string json =
      "{\"dimensions\":2,\"words\":[\"a\"],\"vectors\":{\"a\":[1,0,1,0]},\"\xff\":0}";
  StatusOr<WordVectors> v = LoadWink(dir, json);
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_NE(v->info().metadata_json.find("\"skipped_keys\":[\"\xef\xbf\xbd\"]"), std::string::npos)
      << v->info().metadata_json;
}

}  // namespace
}  // namespace kenning::wordvec
