#include "base/paths.h"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <system_error>

namespace kenning {

std::filesystem::path SharedDataPath() {
  if (const char* env = std::getenv("KENNING_SHARED"); env != nullptr && *env != '\0') {
    return env;
  }
  return KENNING_DEFAULT_SHARED;
}

std::optional<std::filesystem::path> FindSharedData(const std::filesystem::path& relative) {
  std::filesystem::path full = SharedDataPath() / relative;
  std::error_code ec;
  if (std::filesystem::exists(full, ec)) return full;
  return std::nullopt;
}

std::optional<std::string> ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  // A character at a time through a stream iterator took 50 ms for a 15 MB
  // reference file.
  const std::streamoff size = in.tellg();
  in.seekg(0);
  if (size <= 0) {
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::string bytes(static_cast<size_t>(size), '\0');
  in.read(bytes.data(), size);
  bytes.resize(static_cast<size_t>(in.gcount()));
  return bytes;
}

std::string ReadFileBytes(const std::filesystem::path& path) {
  return ReadWholeFile(path).value_or(std::string());
}

}  // namespace kenning
