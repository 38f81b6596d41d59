// kenning's .kvec image (vector_file_format.h) as WordVectors::Open sees a
// file: ParseFile's header and section checks, the metadata, then the
// lookups a server does on a file it never verified (word, FindExact, Find,
// norm) and Verify. The target rewrites the header checksum of its input
// before parsing, so mutations get past it to the checks behind it (the
// unit tests cover a wrong checksum).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_check.h"
#include "wordvec/vector_file_format.h"
#include "wordvec/word_vectors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kenning;
  std::vector<uint8_t> image(data, data + size);
  if (image.size() >= sizeof(kenning::wordvec::kvec::Header)) {
    kenning::wordvec::kvec::Header header;
    std::memcpy(&header, image.data(), sizeof(header));
    header.header_hash = 0;
    header.header_hash = kenning::wordvec::kvec::HashBytes(&header, sizeof(header));
    std::memcpy(image.data(), &header, sizeof(header));
  }
  auto vectors = kenning::wordvec::WordVectors::FromImage(std::move(image), "fuzz.kvec");
  if (!vectors.ok()) {
    fuzz::Require(vectors.status().code() == StatusCode::kDataLoss, "a damaged image is DataLoss");
    return 0;
  }
  // Every lookup must stay inside the image, whatever its sections hold.
  const size_t words = std::min<size_t>(vectors->size(), 256);
  for (size_t i = 0; i < words; ++i) {
    std::string_view word = vectors->word(i);
    std::optional<size_t> found = vectors->FindExact(word);
    fuzz::Require(!found || *found < vectors->size(), "FindExact returns an index in range");
    (void)vectors->Find(word);
    (void)vectors->norm(i);
  }
  const Status verified = vectors->Verify();
  fuzz::Require(verified.ok() || verified.code() == StatusCode::kDataLoss,
                "a damaged image fails Verify with DataLoss");
  return 0;
}
