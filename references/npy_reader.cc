#include "references/npy_reader.h"

#include <cstring>
#include <fstream>
#include <regex>
#include <string>

#include "base/paths.h"

namespace kenning::references {
namespace {

constexpr char kMagic[] = "\x93NUMPY";

}  // namespace

StatusOr<search::Matrix> ReadNpyFloat32(const std::filesystem::path& path) {
  const std::optional<std::string> read = ReadWholeFile(path);
  if (!read) return NotFoundError("cannot open " + path.string());
  const std::string& bytes = *read;
  const std::string where = path.string();
  if (bytes.size() < 10 || bytes.compare(0, 6, kMagic, 6) != 0) {
    return InvalidArgumentError(where + " is not a .npy file (no \\x93NUMPY magic)");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_len = 0, header_at = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
    header_at = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) return DataLossError(where + " is truncated in its header");
    uint32_t len = 0;
    std::memcpy(&len, bytes.data() + 8, 4);
    header_len = len;
    header_at = 12;
  } else {
    return InvalidArgumentError(where + " has unsupported .npy format version " +
                                std::to_string(major));
  }
  if (header_at + header_len > bytes.size())
    return DataLossError(where + " is truncated in its header");
  const std::string header = bytes.substr(header_at, header_len);
  std::smatch m;
  if (!std::regex_search(header, m, std::regex(R"('descr'\s*:\s*'([^']*)')")) || m[1] != "<f4") {
    return InvalidArgumentError(where + " has dtype " + (m.size() > 1 ? m[1].str() : "?") +
                                "; kenning reads float32 ('<f4'): save with a.astype('<f4')");
  }
  if (std::regex_search(header, std::regex(R"('fortran_order'\s*:\s*True)"))) {
    return InvalidArgumentError(where + " is in Fortran order; save np.ascontiguousarray(a)");
  }
  std::smatch shape;
  if (!std::regex_search(header, shape,
                         std::regex(R"('shape'\s*:\s*\(\s*(\d+)\s*,\s*(\d+)\s*\))"))) {
    return InvalidArgumentError(where + " is not a 2-D array (header: " + header +
                                "); save an (n, d) array");
  }
  const int64_t rows = std::stoll(shape[1]), cols = std::stoll(shape[2]);
  const size_t data_at = header_at + header_len;
  const size_t need = static_cast<size_t>(rows) * static_cast<size_t>(cols) * sizeof(float);
  if (bytes.size() - data_at < need) {
    return DataLossError(where + " is truncated: " + std::to_string(rows) + " × " +
                         std::to_string(cols) + " floats need " + std::to_string(need) +
                         " bytes, the file has " + std::to_string(bytes.size() - data_at));
  }
  search::Matrix out(rows, cols);
  std::memcpy(out.data(), bytes.data() + data_at, need);
  return out;
}

Status WriteNpyFloat32(const search::Matrix& m, const std::filesystem::path& path) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(m.rows()) + ", " + std::to_string(m.cols()) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' is a multiple of 64.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return NotFoundError("cannot write " + path.string());
  out.write(kMagic, 6);
  const char version[2] = {1, 0};
  out.write(version, 2);
  const uint16_t len = static_cast<uint16_t>(header.size());
  const char len_bytes[2] = {static_cast<char>(len & 0xFF), static_cast<char>(len >> 8)};
  out.write(len_bytes, 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(reinterpret_cast<const char*>(m.data()),
            static_cast<std::streamsize>(m.size() * sizeof(float)));
  if (!out.flush()) return InternalError("writing " + path.string() + " failed");
  return Status::Ok();
}

}  // namespace kenning::references
