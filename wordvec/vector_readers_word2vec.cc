// word2vec binary reader (the GoogleNews-vectors-negative300.bin layout).

#include <string>
#include <vector>

#include "wordvec/vector_readers_formats.h"

namespace kenning::wordvec {
namespace {
constexpr size_t kMaxWordBytes = 4096;
}  // namespace

Status ReadWord2VecBinary(VectorInput& input, VectorFileWriter& writer) {
  std::string_view line;
  KENNING_ASSIGN_OR_RETURN(bool got, input.NextLine(&line));
  auto header = got ? ParseCountDimHeader(line) : std::nullopt;
  if (!header) {
    return input.ErrorAtOffset(0,
                               "expected the header line 'count dim' of a word2vec binary "
                               "file; check --format");
  }
  const auto [count, dim] = *header;
  Status s = writer.SetDimension(dim);
  if (!s.ok()) return s.WithContext("'" + input.name() + "' header");
  writer.Reserve(ReserveHint(count, input));
  std::vector<float> row(dim);
  std::string word;
  for (uint64_t i = 0; i < count; ++i) {
    // Records may be separated by '\n' (the original word2vec tool writes one).
    while (input.Peek() == '\n') input.Get();
    uint64_t word_offset = input.offset();
    word.clear();
    for (;;) {
      int c = input.Get();
      if (c < 0) {
        if (!input.status().ok()) return input.status();
        return input.ErrorAtOffset(
            input.offset(), "the file ends in word " + std::to_string(i + 1) + " of the " +
                                std::to_string(count) + " the header announces (truncated?)");
      }
      if (c == ' ') break;
      word.push_back(static_cast<char>(c));
      if (word.size() > kMaxWordBytes) {
        return input.ErrorAtOffset(word_offset, "no space after " + std::to_string(kMaxWordBytes) +
                                                    " bytes of word " + std::to_string(i + 1) +
                                                    "; not a word2vec binary file?");
      }
    }
    KENNING_RETURN_IF_ERROR(input.ReadExact(row.data(), row.size() * sizeof(float),
                                            "the vector of '" + word + "' (word " +
                                                std::to_string(i + 1) + " of " +
                                                std::to_string(count) + ")"));
    s = writer.Append(word, row.data());
    if (!s.ok()) {
      return s.WithContext("'" + input.name() + "' at byte offset " + std::to_string(word_offset));
    }
  }
  for (int c = input.Peek(); c == '\n' || c == ' ' || c == '\r'; c = input.Peek()) input.Get();
  if (input.Peek() >= 0) {
    return input.ErrorAtOffset(
        input.offset(),
        "unexpected data after the " + std::to_string(count) + " words the header announces");
  }
  return input.status();
}

}  // namespace kenning::wordvec
