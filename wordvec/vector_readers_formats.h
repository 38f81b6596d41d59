#ifndef KENNING_WORDVEC_VECTOR_READERS_FORMATS_H_
#define KENNING_WORDVEC_VECTOR_READERS_FORMATS_H_

// The per-format readers behind ReadVectorSource (vector_readers.h). Each
// reads `input` to its end into `writer`; errors name input.name() and the
// line, byte offset or word.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string_view>

#include "base/status.h"
#include "wordvec/vector_file_writer.h"
#include "wordvec/vector_readers_input.h"

namespace kenning::wordvec {

//! word2vec binary (GoogleNews-vectors-negative300.bin).
Status ReadWord2VecBinary(VectorInput& input, VectorFileWriter& writer);
//! word2vec text / fastText .vec (`has_header`) or GloVe (no header).
Status ReadTextVectors(VectorInput& input, bool has_header, VectorFileWriter& writer);

//! Parses a whole token as a float (a leading '+' allowed; "nan"/"inf" parse
//! and are rejected later by the writer). False when it is not a number.
bool ParseFloatToken(std::string_view token, float* out);
//! Parses the "count dim" header line of the word2vec layouts.
std::optional<std::pair<uint64_t, uint32_t>> ParseCountDimHeader(std::string_view line);

//! The word count a header announces, as a VectorFileWriter::Reserve hint
//! bounded by what the file can hold (every word takes 2 bytes or more), so
//! a damaged header cannot make a 20-byte file reserve gigabytes.
inline uint64_t ReserveHint(uint64_t announced, const VectorInput& input) {
  return std::min<uint64_t>(announced, input.file_size() / 2);
}

}  // namespace kenning::wordvec

#endif  // KENNING_WORDVEC_VECTOR_READERS_FORMATS_H_
