// word2vec text, fastText .vec and GloVe readers.

#include <charconv>
#include <limits>
#include <string>
#include <vector>

#include "wordvec/vector_readers_formats.h"

namespace kenning::wordvec {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// Splits `line` on runs of spaces and tabs into `tokens` (views into line).
void SplitFields(std::string_view line, std::vector<std::string_view>* tokens) {
  tokens->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    size_t start = i;
    while (i < line.size() && !IsBlank(line[i])) ++i;
    if (i > start) tokens->push_back(line.substr(start, i - start));
  }
}

std::string Shorten(std::string_view s) {
  return s.size() <= 40 ? std::string(s) : std::string(s.substr(0, 40)) + "...";
}

}  // namespace

bool ParseFloatToken(std::string_view token, float* out) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), *out);
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves *out unset: map overflow to Inf (rejected later), underflow to 0.
    bool tiny = token.find_first_of("eE") != std::string_view::npos &&
                token.find("e-") != std::string_view::npos;
    *out = tiny ? 0.0f : std::numeric_limits<float>::infinity();
    return ptr == token.data() + token.size();
  }
  return ec == std::errc() && ptr == token.data() + token.size();
}

std::optional<std::pair<uint64_t, uint32_t>> ParseCountDimHeader(std::string_view line) {
  std::vector<std::string_view> fields;
  SplitFields(line, &fields);
  if (fields.size() != 2) return std::nullopt;
  uint64_t count = 0;
  uint32_t dim = 0;
  auto a = std::from_chars(fields[0].data(), fields[0].data() + fields[0].size(), count);
  auto b = std::from_chars(fields[1].data(), fields[1].data() + fields[1].size(), dim);
  if (a.ec != std::errc() || a.ptr != fields[0].data() + fields[0].size() || b.ec != std::errc() ||
      b.ptr != fields[1].data() + fields[1].size()) {
    return std::nullopt;
  }
  return std::make_pair(count, dim);
}

Status ReadTextVectors(VectorInput& input, bool has_header, VectorFileWriter& writer) {
  std::string_view line;
  uint64_t line_number = 0;
  uint64_t announced = 0;
  if (has_header) {
    KENNING_ASSIGN_OR_RETURN(bool got, input.NextLine(&line));
    line_number = 1;
    auto header = got ? ParseCountDimHeader(line) : std::nullopt;
    if (!header) {
      return input.ErrorAtLine(1, "expected the header 'count dim', got '" + Shorten(line) +
                                      "' (a GloVe file has no header: use --format glove)");
    }
    announced = header->first;
    Status s = writer.SetDimension(header->second);
    if (!s.ok()) return s.WithContext("'" + input.name() + "' line 1");
    writer.Reserve(ReserveHint(announced, input));
  }
  std::vector<std::string_view> fields;
  std::vector<float> row;
  for (;;) {
    KENNING_ASSIGN_OR_RETURN(bool got, input.NextLine(&line));
    if (!got) break;
    ++line_number;
    SplitFields(line, &fields);
    if (fields.empty()) continue;  // blank line
    std::string_view word = fields[0];
    size_t values = fields.size() - 1;
    if (writer.dim() == 0) {
      Status s = writer.SetDimension(static_cast<uint32_t>(values));
      if (!s.ok())
        return s.WithContext("'" + input.name() + "' line " + std::to_string(line_number) + " ('" +
                             Shorten(word) + "')");
    }
    if (values != writer.dim()) {
      return input.ErrorAtLine(
          line_number, "word '" + Shorten(word) + "' has " + std::to_string(values) +
                           " values, expected " + std::to_string(writer.dim()) +
                           (has_header ? " (the header's dimension)" : " (as on the first line)"));
    }
    row.resize(values);
    for (size_t j = 0; j < values; ++j) {
      if (!ParseFloatToken(fields[j + 1], &row[j])) {
        return input.ErrorAtLine(line_number, "word '" + Shorten(word) + "': value " +
                                                  std::to_string(j + 1) + " '" +
                                                  Shorten(fields[j + 1]) + "' is not a number");
      }
    }
    Status s = writer.Append(word, row.data());
    if (!s.ok()) return s.WithContext("'" + input.name() + "' line " + std::to_string(line_number));
  }
  if (has_header && writer.size() != announced) {
    std::string text = "'" + input.name() + "': the header announces " + std::to_string(announced) +
                       " words but the file has " + std::to_string(writer.size());
    return writer.size() < announced ? DataLossError(text + " (truncated?)")
                                     : InvalidArgumentError(text);
  }
  return Status::Ok();
}

}  // namespace kenning::wordvec
