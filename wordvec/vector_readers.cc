#include "wordvec/vector_readers.h"

#include <cstring>
#include <fstream>
#include <vector>

#include "wordvec/vector_readers_formats.h"
#include "wordvec/vector_readers_input.h"
#include "wordvec/wink_json_reader.h"

namespace kenning::wordvec {
namespace {

constexpr size_t kSniffBytes = 64 << 10;

struct FormatName {
  VectorFormat format;
  std::string_view name;
};
constexpr FormatName kFormatNames[] = {
    {VectorFormat::kAuto, "auto"},
    {VectorFormat::kNative, "kvec"},
    {VectorFormat::kWord2VecBinary, "word2vec-bin"},
    {VectorFormat::kWord2VecText, "word2vec-text"},
    {VectorFormat::kGlove, "glove"},
    {VectorFormat::kFastText, "fasttext"},
    {VectorFormat::kWinkJson, "wink-json"},
};

// True when `line` is a word followed by numbers only.
bool LooksLikeTextRow(std::string_view line, size_t* values) {
  size_t pos = line.find_first_of(" \t");
  if (pos == 0 || pos == std::string_view::npos) return false;
  *values = 0;
  while (pos < line.size()) {
    while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t')) ++pos;
    size_t start = pos;
    while (pos < line.size() && line[pos] != ' ' && line[pos] != '\t') ++pos;
    if (pos == start) break;
    float value = 0;
    if (!ParseFloatToken(line.substr(start, pos - start), &value)) return false;
    ++*values;
  }
  return *values > 0;
}

}  // namespace

std::string_view VectorFormatName(VectorFormat format) {
  for (const auto& f : kFormatNames) {
    if (f.format == format) return f.name;
  }
  return "unknown";
}

StatusOr<VectorFormat> ParseVectorFormat(std::string_view name) {
  std::string names;
  for (const auto& f : kFormatNames) {
    if (f.name == name) return f.format;
    names += (names.empty() ? "" : ", ") + std::string(f.name);
  }
  return InvalidArgumentError("unknown vector format '" + std::string(name) + "'; use one of " +
                              names);
}

StatusOr<VectorFormat> DetectVectorFormat(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFoundError("cannot open '" + path.string() + "'; check the path");
  std::string head(kSniffBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (head.size() >= sizeof(kvec::kMagic) &&
      std::memcmp(head.data(), kvec::kMagic, sizeof(kvec::kMagic)) == 0) {
    return VectorFormat::kNative;
  }
  size_t first = head.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && head[first] == '{') return VectorFormat::kWinkJson;
  size_t eol = head.find('\n');
  std::string_view first_line = std::string_view(head).substr(0, eol);
  size_t values = 0;
  if (auto header = ParseCountDimHeader(first_line); header && eol != std::string::npos) {
    std::string_view rest = std::string_view(head).substr(eol + 1);
    size_t eol2 = rest.find('\n');
    bool text = eol2 != std::string_view::npos && LooksLikeTextRow(rest.substr(0, eol2), &values) &&
                values == header->second;
    if (!text) return VectorFormat::kWord2VecBinary;
    return path.extension() == ".vec" ? VectorFormat::kFastText : VectorFormat::kWord2VecText;
  }
  if (LooksLikeTextRow(first_line, &values)) return VectorFormat::kGlove;
  return InvalidArgumentError("cannot tell the format of '" + path.string() +
                              "'; pass --format (word2vec-bin, word2vec-text, glove, fasttext, "
                              "wink-json)");
}

StatusOr<VectorSourceInfo> ReadVectorSource(const std::filesystem::path& path, VectorFormat format,
                                            VectorFileWriter& writer, Progress* progress) {
  if (format == VectorFormat::kAuto) {
    KENNING_ASSIGN_OR_RETURN(format, DetectVectorFormat(path));
  }
  if (format == VectorFormat::kNative) {
    return InvalidArgumentError("'" + path.string() +
                                "' is already a .kvec file; open it with WordVectors::Open");
  }
  KENNING_ASSIGN_OR_RETURN(std::unique_ptr<VectorInput> input, VectorInput::Open(path, progress));
  VectorSourceInfo info;
  info.format = format;
  info.bytes = input->file_size();
  switch (format) {
    case VectorFormat::kWord2VecBinary:
      KENNING_RETURN_IF_ERROR(ReadWord2VecBinary(*input, writer));
      break;
    case VectorFormat::kWord2VecText:
    case VectorFormat::kFastText:
      KENNING_RETURN_IF_ERROR(ReadTextVectors(*input, /*has_header=*/true, writer));
      break;
    case VectorFormat::kGlove:
      KENNING_RETURN_IF_ERROR(ReadTextVectors(*input, /*has_header=*/false, writer));
      break;
    case VectorFormat::kWinkJson: {
      KENNING_ASSIGN_OR_RETURN(info.extra_json, ReadWinkJson(*input, writer));
      break;
    }
    default: return InternalError("unhandled vector format");
  }
  KENNING_ASSIGN_OR_RETURN(info.sha256, input->FinishChecksum());
  return info;
}

}  // namespace kenning::wordvec
