#ifndef KENNING_WORDVEC_VECTOR_READERS_INPUT_H_
#define KENNING_WORDVEC_VECTOR_READERS_INPUT_H_

#include <cstdint>
#include <filesystem>
#include <future>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/progress.h"
#include "base/sha256.h"
#include "base/status_or.h"

namespace kenning::wordvec {

//! Sequential, chunked reading of a vector source file for the format
//! readers: a 4 MiB window (grown only for longer lines), the byte offset of
//! every position for error messages, and the SHA-256 of every byte read, so
//! one pass both converts and checksums the source. Each chunk is hashed on a
//! second thread while the caller parses it. Not thread-safe.
class VectorInput {
 public:
  //! Opens `path`; `progress` (may be null) is updated with the bytes read.
  static StatusOr<std::unique_ptr<VectorInput>> Open(const std::filesystem::path& path,
                                                     Progress* progress);
  ~VectorInput();
  VectorInput(const VectorInput&) = delete;
  VectorInput& operator=(const VectorInput&) = delete;

  //! The file name used in error messages.
  const std::string& name() const { return name_; }
  uint64_t file_size() const { return file_size_; }
  //! Offset in the file of the next byte Peek()/Get() returns.
  uint64_t offset() const { return base_ + pos_; }

  //! The next byte (0-255) without consuming it, or -1 at the end of the file
  //! or after a read error (see status()).
  int Peek() {
    if (pos_ == end_ && !Fill(1)) return -1;
    return static_cast<unsigned char>(buffer_[pos_]);
  }
  int Get() {
    int c = Peek();
    if (c >= 0) ++pos_;
    return c;
  }
  //! Copies the next `size` bytes to `out`. DataLoss naming `what` and the
  //! offset when the file ends first.
  Status ReadExact(void* out, size_t size, std::string_view what);
  //! Sets *line to the next line without its "\n" (or "\r\n"); false at the
  //! end of the file. *line stays valid until the next call on this object.
  StatusOr<bool> NextLine(std::string_view* line);

  //! A read error, or ok.
  const Status& status() const { return status_; }
  //! Reads whatever is left and returns the hex SHA-256 of the whole file.
  StatusOr<std::string> FinishChecksum();

  //! "'<name>' at byte offset N: <message>" (DataLoss when the input ends, else InvalidArgument).
  Status ErrorAtOffset(uint64_t offset, const std::string& message) const;
  Status ErrorAtLine(uint64_t line, const std::string& message) const;

 private:
  VectorInput(int fd, std::string name, uint64_t file_size, Progress* progress);
  //! Makes at least `want` unread bytes available if the file has them.
  bool Fill(size_t want);
  //! Waits until every byte read so far is hashed.
  void WaitForHash();

  int fd_;
  std::string name_;
  uint64_t file_size_;
  Progress* progress_;
  std::vector<char> buffer_;
  size_t pos_ = 0;
  size_t end_ = 0;
  uint64_t base_ = 0;  // file offset of buffer_[0]
  bool eof_ = false;
  Status status_;
  Sha256 sha_;
  std::future<void> hashing_;  // hashes the newest chunk of buffer_
};

}  // namespace kenning::wordvec

#endif  // KENNING_WORDVEC_VECTOR_READERS_INPUT_H_
