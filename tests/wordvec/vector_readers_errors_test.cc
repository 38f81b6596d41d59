// Malformed word2vec / GloVe / fastText inputs: each error names the file and
// the offending line, byte offset or word.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>

#include "tests/wordvec/vector_test_fixture.h"
#include "wordvec/vector_readers.h"
#include "wordvec/word_vectors.h"

namespace kenning::wordvec {
namespace {

using testing::ScratchDir;

// Loads `bytes` as `format` and checks the error code and message fragments.
void ExpectError(const std::string& bytes, VectorFormat format, StatusCode code,
                 std::initializer_list<const char*> fragments) {
  ScratchDir dir;
  std::filesystem::path file = dir.Write("bad.vectors", bytes);
  StatusOr<WordVectors> vectors = WordVectors::Load(file, format);
  ASSERT_FALSE(vectors.ok()) << "loaded " << vectors->size() << " words";
  EXPECT_EQ(vectors.status().code(), code) << vectors.status().ToString();
  EXPECT_NE(vectors.status().message().find("bad.vectors"), std::string::npos)
      << vectors.status().message();
  for (const char* fragment : fragments) {
    EXPECT_NE(vectors.status().message().find(fragment), std::string::npos)
        << "'" << fragment << "' not in: " << vectors.status().message();
  }
}

std::string Floats(std::initializer_list<float> values) {
  std::string out;
  for (float v : values) out.append(reinterpret_cast<const char*>(&v), sizeof(v));
  return out;
}

TEST(TextVectorsErrorsTest, WrongDimensionCountNamesLineAndWord) {
  ExpectError("a 1 2 3\nb 1 2\n", VectorFormat::kGlove, StatusCode::kInvalidArgument,
              {"line 2", "'b'", "2 values", "expected 3"});
  ExpectError("2 3\na 1 2 3\nb 1 2 3 4\n", VectorFormat::kWord2VecText,
              StatusCode::kInvalidArgument, {"line 3", "'b'", "4 values", "expected 3"});
}

TEST(TextVectorsErrorsTest, NonNumericValueNamesTheValue) {
  ExpectError("a 1 2\nb 1 x2\n", VectorFormat::kGlove, StatusCode::kInvalidArgument,
              {"line 2", "'b'", "value 2 'x2' is not a number"});
  ExpectError("a 1 2\nb 1 2.5.1\n", VectorFormat::kGlove, StatusCode::kInvalidArgument,
              {"'2.5.1' is not a number"});
}

TEST(TextVectorsErrorsTest, DuplicateWordNamesBothOccurrences) {
  ExpectError("a 1 2\nb 1 2\na 3 4\n", VectorFormat::kGlove, StatusCode::kInvalidArgument,
              {"line 3", "duplicate word 'a'", "already word 0"});
}

TEST(TextVectorsErrorsTest, NanAndInfinityAreRejected) {
  ExpectError("a 1 2\nb 1 nan\n", VectorFormat::kGlove, StatusCode::kInvalidArgument,
              {"line 2", "'b'", "NaN", "position 1"});
  ExpectError("1 2\nb inf 1\n", VectorFormat::kFastText, StatusCode::kInvalidArgument,
              {"'b'", "infinite", "position 0"});
  ExpectError("a 1e60 1\n", VectorFormat::kGlove, StatusCode::kInvalidArgument,
              {"'a'", "infinite"});
}

// 3e38 is a float (the largest is 3.40e38), but the length of (3e38, 3e38)
// is sqrt(2) · 3e38 = 4.24e38, which is not: its norm would be stored as inf.
TEST(TextVectorsErrorsTest, AVectorLongerThanTheLargestFloatIsRejected) {
  for (VectorFormat format : {VectorFormat::kWord2VecText, VectorFormat::kFastText}) {
    ExpectError("2 2\na 1 0\nb 3e38 -3e38\n", format, StatusCode::kInvalidArgument,
                {"line 3", "'b'", "length 4.24e+38", "largest float", "scale the vectors down"});
  }
  ExpectError("a 1 0\nb 3e38 3e38\n", VectorFormat::kGlove, StatusCode::kInvalidArgument,
              {"line 2", "'b'", "length 4.24e+38", "largest float"});
}

TEST(TextVectorsErrorsTest, TruncatedFileIsDataLoss) {
  ExpectError("3 2\na 1 2\nb 1 2\n", VectorFormat::kWord2VecText, StatusCode::kDataLoss,
              {"announces 3 words but the file has 2", "truncated"});
  // Cut inside the last row.
  ExpectError("2 2\na 1 2\nb 1", VectorFormat::kWord2VecText, StatusCode::kInvalidArgument,
              {"line 3", "'b'", "1 values", "expected 2"});
}

TEST(TextVectorsErrorsTest, MissingHeaderIsExplained) {
  ExpectError("a 1 2\n", VectorFormat::kWord2VecText, StatusCode::kInvalidArgument,
              {"line 1", "header 'count dim'", "--format glove"});
}

TEST(Word2VecBinaryErrorsTest, TruncatedVectorNamesWordAndOffset) {
  // "2 2\n" = bytes 0-3, "a " 4-5, a's floats 6-13, "b " 14-15, b's floats from 16.
  std::string bytes = "2 2\na " + Floats({1, 2}) + "b " + Floats({3});
  ExpectError(bytes, VectorFormat::kWord2VecBinary, StatusCode::kDataLoss,
              {"byte offset 16", "the vector of 'b' (word 2 of 2)", "truncated"});
}

TEST(Word2VecBinaryErrorsTest, FewerWordsThanTheHeaderIsDataLoss) {
  std::string bytes = "3 2\na " + Floats({1, 2}) + "\nb " + Floats({3, 4}) + "\n";
  ExpectError(bytes, VectorFormat::kWord2VecBinary, StatusCode::kDataLoss,
              {"ends in word 3 of the 3"});
}

TEST(Word2VecBinaryErrorsTest, NanDuplicateAndTrailingData) {
  float nan = std::numeric_limits<float>::quiet_NaN();
  ExpectError("2 2\na " + Floats({1, 2}) + "b " + Floats({0, nan}), VectorFormat::kWord2VecBinary,
              StatusCode::kInvalidArgument, {"byte offset 14", "'b'", "NaN", "position 1"});
  ExpectError("2 2\na " + Floats({1, 2}) + "a " + Floats({3, 4}), VectorFormat::kWord2VecBinary,
              StatusCode::kInvalidArgument, {"byte offset 14", "duplicate word 'a'"});
  ExpectError("1 2\na " + Floats({1, 2}) + "\nextra", VectorFormat::kWord2VecBinary,
              StatusCode::kInvalidArgument, {"byte offset 15", "unexpected data after the 1"});
}

TEST(Word2VecBinaryErrorsTest, AVectorLongerThanTheLargestFloatIsRejected) {
  // "2 2\n" = bytes 0-3, "a " 4-5, a's floats 6-13, "b " from 14.
  ExpectError("2 2\na " + Floats({1, 0}) + "b " + Floats({3e38f, 3e38f}),
              VectorFormat::kWord2VecBinary, StatusCode::kInvalidArgument,
              {"byte offset 14", "'b'", "length 4.24e+38", "largest float"});
}

TEST(Word2VecBinaryErrorsTest, WrongDimensionShowsAsMisalignedData) {
  // The header claims 3 floats but rows hold 2: the reader runs out of bytes.
  std::string bytes = "2 3\na " + Floats({1, 2}) + "b " + Floats({3, 4});
  ExpectError(bytes, VectorFormat::kWord2VecBinary, StatusCode::kDataLoss, {"truncated"});
}

TEST(VectorFormatDetectionTest, RejectsFilesOfNoKnownFormat) {
  ScratchDir dir;
  StatusOr<VectorFormat> f = DetectVectorFormat(dir.Write("x.txt", "hello world\n"));
  EXPECT_EQ(f.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(f.status().message().find("--format"), std::string::npos);
  EXPECT_EQ(DetectVectorFormat(dir.path() / "missing.bin").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace kenning::wordvec
