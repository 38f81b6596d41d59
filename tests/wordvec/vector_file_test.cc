// kenning's native .kvec format: round trip, layout, and rejection of
// truncated or inconsistent files.

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>

#include "base/sha256.h"
#include "tests/wordvec/vector_test_fixture.h"
#include "wordvec/vector_file_format.h"
#include "wordvec/vector_file_import.h"
#include "wordvec/vector_file_writer.h"
#include "wordvec/word_vectors.h"

namespace kenning::wordvec {
namespace {

using testing::FixturePath;
using testing::kFixtureCount;
using testing::kFixtureWords;
using testing::ReadFile;
using testing::ScratchDir;

std::filesystem::path ImportFixture(const ScratchDir& dir) {
  std::filesystem::path out = dir.path() / "small.kvec";
  StatusOr<VectorImportResult> r =
      ImportVectorFile(FixturePath("small.glove.txt"), out, VectorFormat::kAuto, nullptr);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return out;
}

void ExpectOpenFails(const std::filesystem::path& path, std::initializer_list<std::string> parts) {
  StatusOr<WordVectors> v = WordVectors::Open(path);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), StatusCode::kDataLoss) << v.status().ToString();
  EXPECT_NE(v.status().message().find(path.string()), std::string::npos) << v.status().message();
  for (const std::string& part : parts) {
    EXPECT_NE(v.status().message().find(part), std::string::npos)
        << "'" << part << "' not in: " << v.status().message();
  }
}

TEST(VectorFileTest, RoundTripKeepsWordsVectorsAndProvenance) {
  ScratchDir dir;
  std::filesystem::path kvec = ImportFixture(dir);
  StatusOr<WordVectors> v = WordVectors::Open(kvec);
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  ASSERT_EQ(v->size(), kFixtureCount);
  for (size_t i = 0; i < kFixtureCount; ++i) {
    EXPECT_EQ(v->word(i), kFixtureWords[i].word);
    EXPECT_EQ(v->FindExact(kFixtureWords[i].word), i);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(v->vector(i)[j], kFixtureWords[i].vector[j]);
  }
  EXPECT_EQ(v->info().format_version, 1u);
  EXPECT_EQ(v->info().source_file, "small.glove.txt");
  EXPECT_EQ(v->info().source_format, "glove");
  EXPECT_EQ(v->info().source_sha256, *Sha256File(FixturePath("small.glove.txt")));
  EXPECT_EQ(v->info().source_bytes, std::filesystem::file_size(FixturePath("small.glove.txt")));
  EXPECT_EQ(v->info().created.size(), 20u) << v->info().created;  // 2026-01-01T00:00:00Z
  EXPECT_TRUE(v->Verify().ok());
  // Load() of a .kvec file is Open().
  StatusOr<WordVectors> loaded = WordVectors::Load(kvec);
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->info().source_format, "glove");
}

TEST(VectorFileTest, LayoutIsAlignedAndDocumented) {
  ScratchDir dir;
  std::string bytes = ReadFile(ImportFixture(dir));
  ASSERT_GE(bytes.size(), wordvec::kvec::kHeaderSize);
  EXPECT_EQ(bytes.substr(0, 8), std::string("KENNVEC\n"));
  wordvec::kvec::Header h;
  std::memcpy(&h, bytes.data(), sizeof(h));
  EXPECT_EQ(h.count, kFixtureCount);
  EXPECT_EQ(h.dim, 4u);
  EXPECT_EQ(h.file_size, bytes.size());
  EXPECT_EQ(h.sections[wordvec::kvec::kMatrix].offset, 4096u);
  EXPECT_EQ(h.sections[wordvec::kvec::kMatrix].size, kFixtureCount * 4 * sizeof(float));
  for (const auto& s : h.sections) EXPECT_EQ(s.offset % 64, 0u);
  // Row 8 ("nature" = 0 3 0 4) as raw little-endian floats.
  float row[4];
  std::memcpy(row, bytes.data() + 4096 + 8 * 16, sizeof(row));
  EXPECT_EQ(row[1], 3.0f);
  EXPECT_EQ(row[3], 4.0f);
}

TEST(VectorFileTest, FileAndMemoryImagesAreIdentical) {
  ScratchDir dir;
  std::filesystem::path path = dir.path() / "w.kvec";
  auto to_file = VectorFileWriter::CreateFile(path);
  ASSERT_TRUE(to_file.ok());
  auto to_memory = VectorFileWriter::CreateInMemory("memory");
  for (VectorFileWriter* w : {to_file->get(), to_memory.get()}) {
    ASSERT_TRUE(w->SetDimension(2).ok());
    // Rows out of order exercise positioned writes.
    ASSERT_TRUE(w->AddWord("x").ok());
    ASSERT_TRUE(w->AddWord("y").ok());
    const float y[] = {0.5f, 1.5f};
    const float x[] = {2.0f, -1.0f};
    ASSERT_TRUE(w->SetRow(1, y).ok());
    ASSERT_TRUE(w->SetRow(0, x).ok());
    VectorFileMetadata meta;
    meta.created = "2026-01-01T00:00:00Z";
    ASSERT_TRUE(w->Finish(meta).ok());
  }
  std::vector<uint8_t> image = to_memory->TakeImage();
  EXPECT_EQ(ReadFile(path), std::string(image.begin(), image.end()));
  StatusOr<WordVectors> v = WordVectors::FromImage(std::move(image), "memory");
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->vector(0)[0], 2.0f);
  EXPECT_EQ(v->vector(1)[1], 1.5f);
}

TEST(VectorFileTest, TruncatedFileIsRejectedWithSizes) {
  ScratchDir dir;
  std::string bytes = ReadFile(ImportFixture(dir));
  std::filesystem::path cut = dir.Write("cut.kvec", bytes.substr(0, bytes.size() - 1));
  ExpectOpenFails(cut, {"records " + std::to_string(bytes.size()) + " bytes", "truncated"});
  cut = dir.Write("header.kvec", bytes.substr(0, 100));
  ExpectOpenFails(cut, {"100 bytes, shorter than the 4096-byte header"});
  cut = dir.Write("empty.kvec", "");
  ExpectOpenFails(cut, {"0 bytes"});
}

TEST(VectorFileTest, InconsistentHeaderIsRejectedNamingTheSection) {
  ScratchDir dir;
  std::string bytes = ReadFile(ImportFixture(dir));
  std::string bad = bytes;
  bad[0] = 'X';
  ExpectOpenFails(dir.Write("magic.kvec", bad), {"bad magic at offset 0"});

  bad = bytes;
  bad[24] = 5;  // dim, without fixing the header checksum
  ExpectOpenFails(dir.Write("dim.kvec", bad), {"header checksum mismatch"});

  // A consistent header whose norms section points past the end of the file.
  wordvec::kvec::Header h;
  std::memcpy(&h, bytes.data(), sizeof(h));
  h.sections[wordvec::kvec::kNorms].offset = wordvec::kvec::AlignUp(bytes.size(), 64);
  h.header_hash = 0;
  h.header_hash = wordvec::kvec::HashBytes(&h, sizeof(h));
  bad = bytes;
  std::memcpy(bad.data(), &h, sizeof(h));
  ExpectOpenFails(dir.Write("norms.kvec", bad), {"norms section at offset", "runs past the end"});

  // A matrix section too small for count x dim.
  std::memcpy(&h, bytes.data(), sizeof(h));
  h.sections[wordvec::kvec::kMatrix].size -= 4;
  h.header_hash = 0;
  h.header_hash = wordvec::kvec::HashBytes(&h, sizeof(h));
  bad = bytes;
  std::memcpy(bad.data(), &h, sizeof(h));
  ExpectOpenFails(dir.Write("matrix.kvec", bad),
                  {"matrix section at offset 4096", "should be 192"});
}

TEST(VectorFileTest, MistypedProvenanceReadsAsAbsent) {
  // The metadata section is outside the header checksum; a member of the
  // wrong type must neither throw nor fail the open (found by kvec_fuzz).
  ScratchDir dir;
  std::string bytes = ReadFile(ImportFixture(dir));
  const std::string field = "\"source_file\":\"small.glove.txt\"";
  size_t at = bytes.find(field);
  ASSERT_NE(at, std::string::npos);
  std::string number = "\"source_file\":7";
  bytes.replace(at, field.size(), number + std::string(field.size() - number.size(), ' '));
  StatusOr<WordVectors> v = WordVectors::Open(dir.Write("meta.kvec", bytes));
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->info().source_file, "");
  EXPECT_EQ(v->info().source_format, "glove");
  EXPECT_TRUE(v->Verify().ok());
}

TEST(VectorFileTest, VerifyFindsDamageOpenDoesNotRead) {
  ScratchDir dir;
  std::string bytes = ReadFile(ImportFixture(dir));
  wordvec::kvec::Header h;
  std::memcpy(&h, bytes.data(), sizeof(h));
  // Overwrite the stored norm of word 1 ("forest", 2.0) with 3.0.
  float three = 3.0f;
  std::memcpy(bytes.data() + h.sections[wordvec::kvec::kNorms].offset + 4, &three, sizeof(three));
  StatusOr<WordVectors> v = WordVectors::Open(dir.Write("norm.kvec", bytes));
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  Status s = v->Verify();
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("word 1 ('forest')"), std::string::npos) << s.message();
}

TEST(VectorFileTest, FailedImportLeavesNoFileAndKeepsTheOldOne) {
  ScratchDir dir;
  std::filesystem::path bad = dir.Write("bad.txt", "a 1 2\nb 1\n");
  std::filesystem::path out = dir.path() / "out.kvec";
  EXPECT_FALSE(ImportVectorFile(bad, out, VectorFormat::kGlove, nullptr).ok());
  EXPECT_FALSE(std::filesystem::exists(out));
  dir.Write("out.kvec", "previous");
  EXPECT_FALSE(ImportVectorFile(bad, out, VectorFormat::kGlove, nullptr).ok());
  EXPECT_EQ(ReadFile(out), "previous");
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 2u);  // bad.txt and out.kvec: no temporary file left behind
}

TEST(VectorFileTest, WriterRejectsInvalidWordsAndRows) {
  auto w = VectorFileWriter::CreateInMemory("m");
  EXPECT_EQ(w->AddWord("").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(w->AddWord(std::string("a\0b", 3)).status().code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(w->SetDimension(1).ok());
  EXPECT_EQ(w->SetDimension(2).code(), StatusCode::kInvalidArgument);
  const float one = 1.0f;
  EXPECT_EQ(w->SetRow(0, &one).code(), StatusCode::kInvalidArgument);  // no word 0 yet
  ASSERT_TRUE(w->Append("a", &one).ok());
  ASSERT_TRUE(w->AddWord("b").ok());
  Status s = w->Finish({});
  EXPECT_NE(s.message().find("(the first is 'b')"), std::string::npos) << s.message();
}

// SOURCE_DATE_EPOCH (seconds) replaces the clock: 1767225600 s after the
// epoch is 2026-01-01T00:00:00Z, and one source converts to the same bytes.
TEST(VectorFileTest, SourceDateEpochMakesTheFileReproducible) {
  ScratchDir dir;
  ASSERT_EQ(::setenv("SOURCE_DATE_EPOCH", "1767225600", 1), 0);
  std::filesystem::path first = ImportFixture(dir);
  std::filesystem::path second = dir.path() / "again.kvec";
  StatusOr<VectorImportResult> again =
      ImportVectorFile(FixturePath("small.glove.txt"), second, VectorFormat::kAuto, nullptr);
  ::unsetenv("SOURCE_DATE_EPOCH");
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  StatusOr<WordVectors> v = WordVectors::Open(first);
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->info().created, "2026-01-01T00:00:00Z");
  EXPECT_EQ(ReadFile(first), ReadFile(second));
}

}  // namespace
}  // namespace kenning::wordvec
