#ifndef KENNING_BASE_SHA256_H_
#define KENNING_BASE_SHA256_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "base/status_or.h"

namespace kenning {

using Sha256Digest = std::array<uint8_t, 32>;

//! Incremental SHA-256 (OpenSSL's libcrypto underneath). Not thread-safe.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(const void* data, size_t size);
  void Update(std::string_view data) { Update(data.data(), data.size()); }
  //! Returns the digest; the object must not be updated afterwards.
  Sha256Digest Final();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! Lower-case hex of bytes.
std::string HexEncode(const uint8_t* data, size_t size);
inline std::string HexEncode(const Sha256Digest& d) { return HexEncode(d.data(), d.size()); }

//! Hex SHA-256 of a string.
std::string Sha256Hex(std::string_view data);

//! Hex SHA-256 of a file's bytes, read in chunks.
StatusOr<std::string> Sha256File(const std::filesystem::path& path);

}  // namespace kenning

#endif  // KENNING_BASE_SHA256_H_
