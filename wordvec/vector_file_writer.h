#ifndef KENNING_WORDVEC_VECTOR_FILE_WRITER_H_
#define KENNING_WORDVEC_VECTOR_FILE_WRITER_H_

#include <cstdint>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/status_or.h"
#include "wordvec/vector_file_format.h"

namespace kenning::wordvec {

//! Provenance recorded in a .kvec file's metadata section.
struct VectorFileMetadata {
  std::string source_file;    //!< file name of the source (no directories)
  std::string source_format;  //!< VectorFormatName(), e.g. "word2vec-bin"
  std::string source_sha256;  //!< hex SHA-256 of the source file's bytes
  uint64_t source_bytes = 0;
  //! ISO 8601 UTC; when empty, Finish() fills in now, or SOURCE_DATE_EPOCH
  //! (seconds) when that is set, for reproducible files.
  std::string created;
  std::string extra_json;  //!< optional JSON object of format-specific facts
};

//! Builds a .kvec image (vector_file_format.h) from a stream of words and
//! rows, without holding the matrix in memory: rows go to the destination as
//! they arrive (buffered), while the vocabulary, norms and hash table (about
//! 40 bytes a word) stay in memory until Finish(). Words get indices in the
//! order they are added; rows may be set in any order. A file destination is
//! written to a temporary file beside it and renamed into place by Finish(),
//! so readers never see a partial file. Not thread-safe.
class VectorFileWriter {
 public:
  //! Writes to `path` (atomically, on Finish()). With `sync_to_disk` the data
  //! is also on disk (write-back started as it goes, fsync before the rename),
  //! so the file survives a power loss, at the disk's write speed; without it
  //! the file survives the process being killed at any point, like any
  //! file written through the page cache.
  static StatusOr<std::unique_ptr<VectorFileWriter>> CreateFile(const std::filesystem::path& path,
                                                                bool sync_to_disk = false);
  //! Builds the image in memory (TakeImage() after Finish()); `name` is used in errors.
  static std::unique_ptr<VectorFileWriter> CreateInMemory(std::string name);

  ~VectorFileWriter();  //!< removes the temporary file of an unfinished write
  VectorFileWriter(const VectorFileWriter&) = delete;
  VectorFileWriter& operator=(const VectorFileWriter&) = delete;

  //! Sets the number of floats per row, once, before the first SetRow().
  Status SetDimension(uint32_t dim);
  uint32_t dim() const { return dim_; }
  //! Capacity hint (a header's word count); not a limit.
  void Reserve(uint64_t count);

  //! Adds a word and returns its index. InvalidArgument for an empty word, a
  //! word with a '\0', or a duplicate (the message names the word and the
  //! index it already has).
  StatusOr<uint64_t> AddWord(std::string_view word);
  //! Sets row `index` to dim() floats. InvalidArgument when the word has no
  //! index yet, already has a row, a value is NaN or infinite (the message
  //! names the word and the value's position), or the row's L2 norm exceeds
  //! the largest float (finite values whose norm would be stored as inf).
  Status SetRow(uint64_t index, const float* values);
  //! AddWord + SetRow.
  Status Append(std::string_view word, const float* values);

  std::optional<uint64_t> Find(std::string_view word) const;
  uint64_t size() const { return offsets_.size() - 1; }
  std::string_view word(uint64_t index) const;
  //! The lowest index whose row was not set yet, or nullopt when all are.
  std::optional<uint64_t> FirstWordWithoutRow() const;

  //! Writes the norms, vocabulary, hash table, metadata and header, and (for a
  //! file) syncs and renames it into place. FailedPrecondition when there are
  //! no words, no dimension, or a word without a row.
  Status Finish(VectorFileMetadata metadata);
  //! The finished image of an in-memory writer.
  std::vector<uint8_t> TakeImage();

  class Sink;

 private:
  VectorFileWriter(std::unique_ptr<Sink> sink, std::string name);
  Status FlushRows();
  //! Waits for the batch being written; its status.
  Status WaitForWrite();
  void Rehash(uint64_t slots);
  Status WriteSections(const VectorFileMetadata& metadata);

  std::unique_ptr<Sink> sink_;
  std::string name_;
  uint32_t dim_ = 0;
  std::string blob_;
  std::vector<uint64_t> offsets_{0};
  std::vector<float> norms_;
  std::vector<bool> has_row_;
  uint64_t rows_set_ = 0;
  std::vector<kvec::HashSlot> slots_;
  // Consecutive rows waiting to be written in one call, and the previous
  // batch, being written on a second thread while the next one fills.
  std::vector<float> staged_;
  uint64_t staged_first_ = 0;
  std::vector<float> writing_;
  std::future<Status> pending_write_;
  bool finished_ = false;
};

}  // namespace kenning::wordvec

#endif  // KENNING_WORDVEC_VECTOR_FILE_WRITER_H_
