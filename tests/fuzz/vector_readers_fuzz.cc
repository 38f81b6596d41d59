// The word-vector source readers through WordVectors::Load, the path of
// `kenning serve --vectors` and `kenning vectors import`: the first input
// byte picks the format (auto-detection, word2vec binary, word2vec text,
// GloVe, fastText, wink JSON), the rest is the file. Whatever a reader
// accepts must come out as a .kvec image that opens and verifies.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <string>

#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_temp_dir.h"
#include "wordvec/vector_file_format.h"
#include "wordvec/vector_readers.h"
#include "wordvec/word_vectors.h"

namespace kenning::fuzz {
namespace {

struct Source {
  wordvec::VectorFormat format;
  const char* file_name;  //!< the extension tells fastText from word2vec text
};

constexpr Source kSources[] = {
    {wordvec::VectorFormat::kAuto, "auto.vec"},
    {wordvec::VectorFormat::kWord2VecBinary, "w2v.bin"},
    {wordvec::VectorFormat::kWord2VecText, "w2v.txt"},
    {wordvec::VectorFormat::kGlove, "glove.txt"},
    {wordvec::VectorFormat::kFastText, "fasttext.vec"},
    {wordvec::VectorFormat::kWinkJson, "wink.json"},
};

}  // namespace
}  // namespace kenning::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kenning;
  if (size < 1) return 0;
  const fuzz::Source& source = fuzz::kSources[data[0] % std::size(fuzz::kSources)];
  auto path = fuzz::WriteTempFile(source.file_name, data + 1, size - 1);
  auto vectors = wordvec::WordVectors::Load(path, source.format);
  if (!vectors.ok()) return 0;
  // Auto-detection opens a .kvec file as it is, unverified (kvec_fuzz's part).
  const bool native =
      size - 1 >= sizeof(wordvec::kvec::kMagic) &&
      std::memcmp(data + 1, wordvec::kvec::kMagic, sizeof(wordvec::kvec::kMagic)) == 0;
  if (native) return 0;
  fuzz::Require(vectors->size() > 0 && vectors->dim() > 0, "a loaded file has words");
  fuzz::Require(vectors->Verify().ok(), "an image the writer built verifies");
  fuzz::Require(vectors->Find(vectors->word(0)).ok(), "the first word is found");
  return 0;
}
