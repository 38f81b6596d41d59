#include "wordvec/vector_readers_input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace kenning::wordvec {
namespace {
constexpr size_t kWindowBytes = 4 << 20;
}  // namespace

StatusOr<std::unique_ptr<VectorInput>> VectorInput::Open(const std::filesystem::path& path,
                                                         Progress* progress) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return NotFoundError("cannot open '" + path.string() + "': " + std::strerror(errno) +
                         "; check the path");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return InvalidArgumentError("'" + path.string() + "' is not a regular file");
  }
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
  return std::unique_ptr<VectorInput>(
      new VectorInput(fd, path.filename().string(), static_cast<uint64_t>(st.st_size), progress));
}

VectorInput::VectorInput(int fd, std::string name, uint64_t file_size, Progress* progress)
    : fd_(fd), name_(std::move(name)), file_size_(file_size), progress_(progress) {
  // A small file gets a window of its size, not 4 MiB (Fill grows it on demand).
  buffer_.resize(static_cast<size_t>(std::min<uint64_t>(kWindowBytes, file_size + 1)));
}

VectorInput::~VectorInput() {
  WaitForHash();
  ::close(fd_);
}

void VectorInput::WaitForHash() {
  if (hashing_.valid()) hashing_.get();
}

bool VectorInput::Fill(size_t want) {
  while (end_ - pos_ < want && !eof_) {
    WaitForHash();   // the window is about to move
    if (pos_ > 0) {  // slide the unread bytes to the front
      std::memmove(buffer_.data(), buffer_.data() + pos_, end_ - pos_);
      base_ += pos_;
      end_ -= pos_;
      pos_ = 0;
    }
    if (buffer_.size() < want) buffer_.resize(want + kWindowBytes);
    ssize_t n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      status_ = DataLossError("read error in '" + name_ + "' at byte offset " +
                              std::to_string(base_ + end_) + ": " + std::strerror(errno));
      eof_ = true;
      break;
    }
    if (n == 0) {
      eof_ = true;
      break;
    }
    const char* chunk = buffer_.data() + end_;
    hashing_ = std::async(std::launch::async,
                          [this, chunk, n] { sha_.Update(chunk, static_cast<size_t>(n)); });
    end_ += static_cast<size_t>(n);
    if (progress_ != nullptr) progress_->Update(base_ + end_);
  }
  return end_ - pos_ >= want;
}

Status VectorInput::ReadExact(void* out, size_t size, std::string_view what) {
  if (end_ - pos_ < size && !Fill(size)) {
    if (!status_.ok()) return status_;
    return DataLossError("'" + name_ + "' at byte offset " + std::to_string(offset()) +
                         ": the file ends inside " + std::string(what) + " (" +
                         std::to_string(end_ - pos_) + " of " + std::to_string(size) +
                         " bytes left; truncated?)");
  }
  std::memcpy(out, buffer_.data() + pos_, size);
  pos_ += size;
  return Status::Ok();
}

StatusOr<bool> VectorInput::NextLine(std::string_view* line) {
  size_t scanned = 0;  // bytes after pos_ known to hold no '\n'
  for (;;) {
    const char* begin = buffer_.data() + pos_;
    const void* nl = std::memchr(begin + scanned, '\n', end_ - pos_ - scanned);
    if (nl != nullptr) {
      size_t length = static_cast<const char*>(nl) - begin;
      pos_ += length + 1;
      if (length > 0 && begin[length - 1] == '\r') --length;
      *line = std::string_view(begin, length);
      return true;
    }
    scanned = end_ - pos_;
    if (eof_ || !Fill(scanned + 1)) {
      if (!status_.ok()) return status_;
      if (end_ == pos_) return false;
      // The last line has no '\n'.
      size_t length = end_ - pos_;
      *line = std::string_view(buffer_.data() + pos_, length);
      pos_ = end_;
      return true;
    }
  }
}

StatusOr<std::string> VectorInput::FinishChecksum() {
  pos_ = end_;
  while (Fill(1)) pos_ = end_;
  WaitForHash();
  if (!status_.ok()) return status_;
  return HexEncode(sha_.Final());
}

Status VectorInput::ErrorAtOffset(uint64_t offset, const std::string& message) const {
  std::string text = "'" + name_ + "' at byte offset " + std::to_string(offset) + ": " + message;
  return offset >= file_size_ ? DataLossError(text) : InvalidArgumentError(text);
}

Status VectorInput::ErrorAtLine(uint64_t line, const std::string& message) const {
  return InvalidArgumentError("'" + name_ + "' line " + std::to_string(line) + ": " + message);
}

}  // namespace kenning::wordvec
