#ifndef KENNING_WORDVEC_WORD_VECTORS_H_
#define KENNING_WORDVEC_WORD_VECTORS_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/progress.h"
#include "base/status_or.h"
#include "search/types.h"
#include "wordvec/vector_file_format.h"
#include "wordvec/vector_readers.h"

namespace kenning::wordvec {

//! Provenance of a vector file (the .kvec metadata section).
struct VectorFileInfo {
  std::string path;  //!< the file opened or loaded
  uint32_t format_version = 0;
  std::string source_file;    //!< file name of the converted source
  std::string source_format;  //!< e.g. "wink-json", "word2vec-bin"
  std::string source_sha256;
  uint64_t source_bytes = 0;
  std::string created;        //!< ISO 8601 UTC
  std::string metadata_json;  //!< the whole metadata object
};

//! One result of WordVectors::Nearest.
struct Neighbor {
  size_t index;      //!< word index (= frequency rank in the usual files)
  float similarity;  //!< cosine similarity in [-1, 1]
};

//! `text` with A-Z mapped to a-z (other bytes, including UTF-8, unchanged):
//! the case folding of WordVectors::Find.
std::string AsciiLower(std::string_view text);

//! A read-only vocabulary of word vectors: `size()` words of `dim()` floats,
//! in the source's order (descending frequency for word2vec, GloVe, fastText
//! and wink files, so an index is a frequency rank). A .kvec file is used in
//! place through mmap: Open() is O(1) in the file size and only touched pages
//! become resident. Immutable after construction, so all const methods are
//! safe to call from many threads at once. Move-only.
class WordVectors {
 public:
  //! Maps a .kvec file. DataLoss (naming the file and section/offset) for a
  //! truncated or inconsistent file, NotFound when it cannot be opened.
  static StatusOr<WordVectors> Open(const std::filesystem::path& path);
  //! Opens a .kvec file, or reads any other format (vector_readers.h) into
  //! memory. `progress` (may be null) sees the bytes read.
  static StatusOr<WordVectors> Load(const std::filesystem::path& path,
                                    VectorFormat format = VectorFormat::kAuto,
                                    Progress* progress = nullptr);
  //! Uses a .kvec image held in memory (VectorFileWriter::TakeImage()).
  static StatusOr<WordVectors> FromImage(std::vector<uint8_t> image, std::string name);

  WordVectors(WordVectors&&) noexcept;
  WordVectors& operator=(WordVectors&&) noexcept;
  ~WordVectors();

  size_t size() const { return static_cast<size_t>(view_.header->count); }
  size_t dim() const { return view_.header->dim; }
  //! The word at `index` < size(); empty if the file's offsets are damaged.
  std::string_view word(size_t index) const;

  //! The index of exactly `word`, or nullopt.
  std::optional<size_t> FindExact(std::string_view word) const;
  //! Case-aware lookup: `word` exactly, else its ASCII lower-case form. NotFound
  //! names the word (and the forms tried) when it is out of vocabulary.
  StatusOr<size_t> Find(std::string_view word) const;

  //! Row `index` (dim() floats, not normalised), a view into the file.
  Eigen::Map<const search::Vector> vector(size_t index) const {
    return Eigen::Map<const search::Vector>(view_.matrix + index * dim(),
                                            static_cast<Eigen::Index>(dim()));
  }
  //! The L2 norm of row `index` (stored, not recomputed).
  float norm(size_t index) const { return view_.norms[index]; }
  //! All rows (size() x dim()).
  search::MatrixView matrix() const {
    return search::MatrixView(view_.matrix, static_cast<Eigen::Index>(size()),
                              static_cast<Eigen::Index>(dim()));
  }

  //! The `k` words of highest cosine similarity to `query` (dim() floats),
  //! best first, over the whole vocabulary, skipping `exclude` and zero rows.
  //! InvalidArgument for a wrong dimension or a zero/non-finite query. Scans
  //! in blocks of rows (one matrix-vector product each) with the stored norms;
  //! a large vocabulary is split over up to 4 threads (one per core).
  StatusOr<std::vector<Neighbor>> Nearest(const search::Vector& query, size_t k,
                                          std::span<const size_t> exclude = {}) const;

  const VectorFileInfo& info() const { return info_; }

  //! Reads the whole file and checks what Open() does not: every word offset,
  //! that every word is found through the hash table, that values are finite
  //! and that the stored norms match the rows. DataLoss naming the word.
  Status Verify() const;

 private:
  struct Storage;
  WordVectors(std::unique_ptr<Storage> storage, kvec::FileView view, VectorFileInfo info);
  static StatusOr<WordVectors> FromStorage(std::unique_ptr<Storage> storage, const uint8_t* data,
                                           size_t size, std::string name);

  std::unique_ptr<Storage> storage_;
  kvec::FileView view_;
  VectorFileInfo info_;
};

}  // namespace kenning::wordvec

#endif  // KENNING_WORDVEC_WORD_VECTORS_H_
