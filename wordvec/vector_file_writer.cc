#include "wordvec/vector_file_writer.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <utility>

#include "base/utc_time.h"

namespace kenning::wordvec {

//! Where the image bytes go: positioned writes, then Commit().
class VectorFileWriter::Sink {
 public:
  virtual ~Sink() = default;
  virtual Status Write(uint64_t offset, const void* data, size_t size) = 0;
  virtual Status Commit() = 0;
  virtual std::vector<uint8_t> TakeImage() { return {}; }
};

namespace {

constexpr size_t kStagingBytes = 4 << 20;
// The file sink starts write-back every this many bytes, so the final fsync
// waits only for the tail instead of the whole file.
constexpr uint64_t kWritebackBytes = 64 << 20;

// Writes to a temporary file beside the target and renames it on Commit.
class FileSink : public VectorFileWriter::Sink {
 public:
  FileSink(std::filesystem::path target, std::string temp, int fd, bool sync)
      : target_(std::move(target)), temp_(std::move(temp)), fd_(fd), sync_(sync) {}
  ~FileSink() override {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(temp_.c_str());
  }

  Status Write(uint64_t offset, const void* data, size_t size) override {
    const char* p = static_cast<const char*>(data);
    const uint64_t written = size;
    while (size > 0) {
      ssize_t n = ::pwrite(fd_, p, size, static_cast<off_t>(offset));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return Error("cannot write");
      p += n;
      offset += static_cast<uint64_t>(n);
      size -= static_cast<size_t>(n);
    }
    unflushed_ += written;
    if (sync_ && unflushed_ >= kWritebackBytes) {
      ::sync_file_range(fd_, 0, 0, SYNC_FILE_RANGE_WRITE);  // start, do not wait
      unflushed_ = 0;
    }
    return Status::Ok();
  }

  Status Commit() override {
    if (::fchmod(fd_, 0644) != 0) return Error("cannot set the mode of");
    if (sync_ && ::fsync(fd_) != 0) return Error("cannot sync");
    if (::close(fd_) != 0) {
      fd_ = -1;
      return Error("cannot close");
    }
    fd_ = -1;
    if (::rename(temp_.c_str(), target_.c_str()) != 0) return Error("cannot rename into place");
    committed_ = true;
    if (!sync_) return Status::Ok();
    std::filesystem::path dir = target_.parent_path();
    int dir_fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir_fd >= 0) {
      ::fsync(dir_fd);
      ::close(dir_fd);
    }
    return Status::Ok();
  }

 private:
  Status Error(const char* what) {
    return InternalError(std::string(what) + " '" + temp_ + "' (for '" + target_.string() +
                         "'): " + std::strerror(errno) + "; check free disk space");
  }

  std::filesystem::path target_;
  std::string temp_;
  int fd_;
  bool sync_;
  uint64_t unflushed_ = 0;
  bool committed_ = false;
};

class MemorySink : public VectorFileWriter::Sink {
 public:
  Status Write(uint64_t offset, const void* data, size_t size) override {
    if (bytes_.size() < offset + size) bytes_.resize(offset + size);
    std::memcpy(bytes_.data() + offset, data, size);
    return Status::Ok();
  }
  Status Commit() override { return Status::Ok(); }
  std::vector<uint8_t> TakeImage() override { return std::move(bytes_); }

 private:
  std::vector<uint8_t> bytes_;
};

}  // namespace

StatusOr<std::unique_ptr<VectorFileWriter>> VectorFileWriter::CreateFile(
    const std::filesystem::path& path, bool sync_to_disk) {
  std::string temp = path.string() + ".tmp.XXXXXX";
  int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    return NotFoundError("cannot create a file beside '" + path.string() +
                         "': " + std::strerror(errno) + "; check that the folder exists");
  }
  return std::unique_ptr<VectorFileWriter>(new VectorFileWriter(
      std::make_unique<FileSink>(path, temp, fd, sync_to_disk), path.string()));
}

std::unique_ptr<VectorFileWriter> VectorFileWriter::CreateInMemory(std::string name) {
  return std::unique_ptr<VectorFileWriter>(
      new VectorFileWriter(std::make_unique<MemorySink>(), std::move(name)));
}

VectorFileWriter::VectorFileWriter(std::unique_ptr<Sink> sink, std::string name)
    : sink_(std::move(sink)), name_(std::move(name)) {
  slots_.assign(1024, kvec::HashSlot{kvec::kEmptySlot, 0});
}

VectorFileWriter::~VectorFileWriter() { (void)WaitForWrite(); }

Status VectorFileWriter::SetDimension(uint32_t dim) {
  if (dim_ != 0 && dim != dim_) {
    return InvalidArgumentError("dimension " + std::to_string(dim) + " differs from " +
                                std::to_string(dim_) + " set before");
  }
  if (dim == 0 || dim > kvec::kMaxDim) {
    return InvalidArgumentError("dimension " + std::to_string(dim) + " is out of range (1-" +
                                std::to_string(kvec::kMaxDim) + ")");
  }
  dim_ = dim;
  return Status::Ok();
}

void VectorFileWriter::Reserve(uint64_t count) {
  count = std::min<uint64_t>(count, uint64_t{1} << 28);
  offsets_.reserve(count + 1);
  norms_.reserve(count);
  has_row_.reserve(count);
  uint64_t slots = slots_.size();
  while (slots <= 2 * count) slots *= 2;
  if (slots != slots_.size()) Rehash(slots);
}

std::string_view VectorFileWriter::word(uint64_t index) const {
  return std::string_view(blob_).substr(offsets_[index], offsets_[index + 1] - offsets_[index]);
}

std::optional<uint64_t> VectorFileWriter::Find(std::string_view word) const {
  uint64_t hash = kvec::HashWord(word);
  uint64_t mask = slots_.size() - 1;
  for (uint64_t i = hash & mask;; i = (i + 1) & mask) {
    const kvec::HashSlot& slot = slots_[i];
    if (slot.index == kvec::kEmptySlot) return std::nullopt;
    if (slot.tag == static_cast<uint32_t>(hash >> 32) && this->word(slot.index) == word) {
      return slot.index;
    }
  }
}

void VectorFileWriter::Rehash(uint64_t slots) {
  slots_.assign(slots, kvec::HashSlot{kvec::kEmptySlot, 0});
  uint64_t mask = slots - 1;
  for (uint64_t w = 0; w < size(); ++w) {
    uint64_t hash = kvec::HashWord(word(w));
    uint64_t i = hash & mask;
    while (slots_[i].index != kvec::kEmptySlot) i = (i + 1) & mask;
    slots_[i] = {static_cast<uint32_t>(w), static_cast<uint32_t>(hash >> 32)};
  }
}

StatusOr<uint64_t> VectorFileWriter::AddWord(std::string_view word) {
  if (word.empty()) return InvalidArgumentError("empty word");
  if (word.find('\0') != std::string_view::npos) {
    return InvalidArgumentError("word '" + std::string(word.substr(0, word.find('\0'))) +
                                "\\0...' contains a NUL byte");
  }
  if (std::optional<uint64_t> existing = Find(word)) {
    return InvalidArgumentError("duplicate word '" + std::string(word) + "' (already word " +
                                std::to_string(*existing) + ")");
  }
  if (size() >= kvec::kMaxWords) return ResourceExhaustedError("more than 2^32 - 2 words");
  if (2 * (size() + 1) > slots_.size()) Rehash(slots_.size() * 2);
  uint64_t index = size();
  uint64_t hash = kvec::HashWord(word);
  uint64_t mask = slots_.size() - 1;
  uint64_t i = hash & mask;
  while (slots_[i].index != kvec::kEmptySlot) i = (i + 1) & mask;
  slots_[i] = {static_cast<uint32_t>(index), static_cast<uint32_t>(hash >> 32)};
  blob_.append(word);
  offsets_.push_back(blob_.size());
  norms_.push_back(0.0f);
  has_row_.push_back(false);
  return index;
}

Status VectorFileWriter::SetRow(uint64_t index, const float* values) {
  if (dim_ == 0) return FailedPreconditionError("SetRow before SetDimension");
  if (index >= size()) {
    return InvalidArgumentError("row " + std::to_string(index) + " has no word (" +
                                std::to_string(size()) + " words so far)");
  }
  if (has_row_[index]) {
    return InvalidArgumentError("duplicate vector for word '" + std::string(word(index)) + "'");
  }
  const Eigen::Map<const Eigen::VectorXf> row(values, dim_);
  if (!row.allFinite()) {
    uint32_t j = 0;
    while (std::isfinite(values[j])) ++j;
    return InvalidArgumentError("word '" + std::string(word(index)) + "' has " +
                                (std::isnan(values[j]) ? "NaN" : "an infinite value") +
                                " at position " + std::to_string(j) + " of " +
                                std::to_string(dim_));
  }
  // Finite values can still have a length beyond float's range (two values
  // of 3e38): such a row has no cosine similarity, and its norm would be
  // stored as inf.
  const double norm = std::sqrt(row.cast<double>().squaredNorm());
  if (!(norm <= std::numeric_limits<float>::max())) {
    char length[32];
    std::snprintf(length, sizeof(length), "%.3g", norm);
    return InvalidArgumentError("word '" + std::string(word(index)) + "' has a vector of length " +
                                length +
                                ", beyond the largest float (3.4e+38), so it has no "
                                "cosine similarity; scale the vectors down or leave the word out");
  }
  norms_[index] = static_cast<float>(norm);
  has_row_[index] = true;
  ++rows_set_;

  uint64_t staged_rows = staged_.size() / dim_;
  if (staged_rows > 0 &&
      (index != staged_first_ + staged_rows || staged_.size() * sizeof(float) >= kStagingBytes)) {
    KENNING_RETURN_IF_ERROR(FlushRows());
  }
  if (staged_.empty()) staged_first_ = index;
  staged_.insert(staged_.end(), values, values + dim_);
  return Status::Ok();
}

std::optional<uint64_t> VectorFileWriter::FirstWordWithoutRow() const {
  if (rows_set_ == size()) return std::nullopt;
  uint64_t i = 0;
  while (has_row_[i]) ++i;
  return i;
}

Status VectorFileWriter::Append(std::string_view word, const float* values) {
  KENNING_ASSIGN_OR_RETURN(uint64_t index, AddWord(word));
  return SetRow(index, values);
}

Status VectorFileWriter::WaitForWrite() {
  if (!pending_write_.valid()) return Status::Ok();
  return pending_write_.get();
}

Status VectorFileWriter::FlushRows() {
  if (staged_.empty()) return Status::Ok();
  KENNING_RETURN_IF_ERROR(WaitForWrite());
  writing_.swap(staged_);
  staged_.clear();
  uint64_t offset = kvec::kHeaderSize + staged_first_ * dim_ * sizeof(float);
  pending_write_ = std::async(std::launch::async, [this, offset] {
    return sink_->Write(offset, writing_.data(), writing_.size() * sizeof(float));
  });
  return Status::Ok();
}

Status VectorFileWriter::Finish(VectorFileMetadata metadata) {
  if (finished_) return FailedPreconditionError("Finish called twice");
  if (size() == 0) return FailedPreconditionError("'" + name_ + "': no words were read");
  if (dim_ == 0) return FailedPreconditionError("'" + name_ + "': no dimension was set");
  if (std::optional<uint64_t> missing = FirstWordWithoutRow()) {
    return InvalidArgumentError(std::to_string(size() - rows_set_) +
                                " words have no vector (the first is '" +
                                std::string(word(*missing)) + "')");
  }
  KENNING_RETURN_IF_ERROR(FlushRows());
  KENNING_RETURN_IF_ERROR(WaitForWrite());
  if (metadata.created.empty()) metadata.created = FormatUtcSeconds(NowOrSourceDateEpoch());
  KENNING_RETURN_IF_ERROR(WriteSections(metadata));
  KENNING_RETURN_IF_ERROR(sink_->Commit());
  finished_ = true;
  return Status::Ok();
}

Status VectorFileWriter::WriteSections(const VectorFileMetadata& metadata) {
  nlohmann::json meta = {{"format", "kvec"},
                         {"format_version", kvec::kVersion},
                         {"source_file", metadata.source_file},
                         {"source_format", metadata.source_format},
                         {"source_sha256", metadata.source_sha256},
                         {"source_bytes", metadata.source_bytes},
                         {"created", metadata.created},
                         {"count", size()},
                         {"dim", dim_}};
  if (!metadata.extra_json.empty()) {
    meta["extra"] = nlohmann::json::parse(metadata.extra_json, nullptr, false);
  }
  std::string meta_text = meta.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);

  kvec::Header h{};
  std::memcpy(h.magic, kvec::kMagic, sizeof(h.magic));
  h.version = kvec::kVersion;
  h.header_size = kvec::kHeaderSize;
  h.count = size();
  h.dim = dim_;
  h.hash_slots = slots_.size();
  const void* data[kvec::kSectionCount] = {nullptr,      norms_.data(), offsets_.data(),
                                           blob_.data(), slots_.data(), meta_text.data()};
  uint64_t sizes[kvec::kSectionCount] = {
      size() * dim_ * sizeof(float),          norms_.size() * sizeof(float),
      offsets_.size() * sizeof(uint64_t),     blob_.size(),
      slots_.size() * sizeof(kvec::HashSlot), meta_text.size()};
  uint64_t offset = kvec::kHeaderSize;
  for (uint32_t s = 0; s < kvec::kSectionCount; ++s) {
    offset = kvec::AlignUp(offset, kvec::kSectionAlignment);
    h.sections[s] = {offset, sizes[s]};
    if (data[s] != nullptr && sizes[s] > 0) {
      KENNING_RETURN_IF_ERROR(sink_->Write(offset, data[s], sizes[s]));
    }
    offset += sizes[s];
  }
  h.file_size = offset;
  h.header_hash = kvec::HashBytes(&h, sizeof(h));
  std::vector<uint8_t> page(kvec::kHeaderSize, 0);
  std::memcpy(page.data(), &h, sizeof(h));
  return sink_->Write(0, page.data(), page.size());
}

std::vector<uint8_t> VectorFileWriter::TakeImage() { return sink_->TakeImage(); }

}  // namespace kenning::wordvec
