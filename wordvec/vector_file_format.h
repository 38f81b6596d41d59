#ifndef KENNING_WORDVEC_VECTOR_FILE_FORMAT_H_
#define KENNING_WORDVEC_VECTOR_FILE_FORMAT_H_

// The on-disk layout of kenning's native word-vector file (.kvec), designed
// to be used straight from an mmap: nothing is parsed or indexed at open, and
// only the pages a lookup or a scan touches become resident.
//
//   offset 0     Header (below), zero-padded to kHeaderSize (one page)
//   kHeaderSize  matrix: count x dim float32, row-major (row i = word i)
//   ...          norms: count float32, the L2 norm of each row
//   ...          word offsets: count + 1 uint64; word i is
//                blob[offsets[i], offsets[i + 1])
//   ...          word blob: the words' UTF-8 bytes, concatenated
//   ...          hash table: hash_slots HashSlot (open addressing, linear probing)
//   ...          metadata: a JSON object (source file, format, SHA-256, date)
//
// Every section starts at a multiple of kSectionAlignment. All integers and
// floats are little-endian. Words are in the source's order, which for
// word2vec, GloVe, fastText and wink files is descending frequency, so a
// word's index is its frequency rank.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "base/status_or.h"

namespace kenning::wordvec::kvec {

static_assert(std::endian::native == std::endian::little, "the .kvec layout is little-endian");

inline constexpr char kMagic[8] = {'K', 'E', 'N', 'N', 'V', 'E', 'C', '\n'};
inline constexpr uint32_t kVersion = 1;
inline constexpr uint64_t kHeaderSize = 4096;
inline constexpr uint64_t kSectionAlignment = 64;
inline constexpr uint32_t kEmptySlot = 0xFFFFFFFFu;
//! Word indices are stored as uint32 in the hash table.
inline constexpr uint64_t kMaxWords = 0xFFFFFFFEull;
inline constexpr uint32_t kMaxDim = 1u << 16;
inline constexpr uint64_t kMaxMetadataBytes = 1u << 20;

enum Section : uint32_t {
  kMatrix = 0,
  kNorms,
  kWordOffsets,
  kWordBlob,
  kHashTable,
  kMetadata,
  kSectionCount
};

//! Human-readable section name for error messages ("word offsets").
std::string_view SectionName(uint32_t section);

struct SectionEntry {
  uint64_t offset;  //!< bytes from the start of the file
  uint64_t size;    //!< bytes
};

struct Header {
  char magic[8];
  uint32_t version;
  uint32_t header_size;  //!< kHeaderSize
  uint64_t count;        //!< words
  uint32_t dim;          //!< floats per word
  uint32_t flags;        //!< 0; reserved
  uint64_t hash_slots;   //!< a power of two > count
  uint64_t file_size;    //!< total bytes; detects truncation
  SectionEntry sections[kSectionCount];
  uint64_t header_hash;  //!< HashBytes of this struct with header_hash = 0
};
static_assert(sizeof(Header) == 152);

//! One hash-table slot: the word's index (kEmptySlot when free) and the high
//! 32 bits of its hash, so most probes never touch the word blob.
struct HashSlot {
  uint32_t index;
  uint32_t tag;
};
static_assert(sizeof(HashSlot) == 8);

//! FNV-1a, 64 bit. The slot is hash & (slots - 1), the tag hash >> 32.
uint64_t HashBytes(const void* data, size_t size);
inline uint64_t HashWord(std::string_view word) { return HashBytes(word.data(), word.size()); }

inline uint64_t AlignUp(uint64_t value, uint64_t alignment) {
  return (value + alignment - 1) / alignment * alignment;
}

//! Pointers into a validated .kvec image (file mapping or memory buffer).
struct FileView {
  const Header* header = nullptr;
  const float* matrix = nullptr;
  const float* norms = nullptr;
  const uint64_t* word_offsets = nullptr;
  const char* word_blob = nullptr;
  uint64_t word_blob_size = 0;
  const HashSlot* hash_table = nullptr;
  std::string_view metadata;
};

//! Checks the header and the section table of `size` bytes at `data` (magic,
//! version, header checksum, file length, every section's offset, alignment,
//! size and overlap, the first and last word offsets) and returns the views.
//! DataLoss names `name` and the offending section or offset. O(1): the
//! matrix and the per-word sections are not read.
StatusOr<FileView> ParseFile(const uint8_t* data, size_t size, std::string_view name);

}  // namespace kenning::wordvec::kvec

#endif  // KENNING_WORDVEC_VECTOR_FILE_FORMAT_H_
