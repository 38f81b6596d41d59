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

std::string ReadFileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace kenning
