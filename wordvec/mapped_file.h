#ifndef KENNING_WORDVEC_MAPPED_FILE_H_
#define KENNING_WORDVEC_MAPPED_FILE_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>

#include "base/status_or.h"

namespace kenning::wordvec {

//! A whole file mapped read-only into memory (mmap, MAP_SHARED). Opening costs
//! a few system calls whatever the size; only the pages that are read become
//! resident, and the kernel may drop them again under memory pressure. The
//! mapping is immutable, so concurrent readers need no locking. Move-only.
class MappedFile {
 public:
  //! Maps `path`. NotFound when it cannot be opened; an empty file maps to
  //! size() == 0 with data() == nullptr.
  static StatusOr<MappedFile> Open(const std::filesystem::path& path);

  MappedFile() = default;
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  const uint8_t* data() const { return data_; }
  size_t size() const { return size_; }
  const std::filesystem::path& path() const { return path_; }

  //! Hints that [offset, offset + length) will be read soon (madvise WILLNEED).
  void Prefetch(size_t offset, size_t length) const;

 private:
  void Release();

  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
  std::filesystem::path path_;
};

}  // namespace kenning::wordvec

#endif  // KENNING_WORDVEC_MAPPED_FILE_H_
