#include "wordvec/vector_file_format.h"

#include <algorithm>
#include <array>
#include <cstring>

namespace kenning::wordvec::kvec {
namespace {

Status Corrupt(std::string_view name, const std::string& what) {
  return DataLossError("'" + std::string(name) + "' is not a valid .kvec file: " + what +
                       "; re-create it with 'kenning vectors import'");
}

// a * b, or false on overflow.
bool MulOk(uint64_t a, uint64_t b, uint64_t* out) { return !__builtin_mul_overflow(a, b, out); }

}  // namespace

std::string_view SectionName(uint32_t section) {
  switch (section) {
    case kMatrix: return "matrix";
    case kNorms: return "norms";
    case kWordOffsets: return "word offsets";
    case kWordBlob: return "word blob";
    case kHashTable: return "hash table";
    case kMetadata: return "metadata";
    default: return "unknown section";
  }
}

uint64_t HashBytes(const void* data, size_t size) {
  const auto* p = static_cast<const uint8_t*>(data);
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

StatusOr<FileView> ParseFile(const uint8_t* data, size_t size, std::string_view name) {
  if (size < kHeaderSize) {
    return Corrupt(name, "the file is " + std::to_string(size) + " bytes, shorter than the " +
                             std::to_string(kHeaderSize) + "-byte header (truncated?)");
  }
  Header h;
  std::memcpy(&h, data, sizeof(h));
  if (std::memcmp(h.magic, kMagic, sizeof(kMagic)) != 0) {
    return Corrupt(name,
                   "bad magic at offset 0 (not a .kvec file; to read word2vec, GloVe, "
                   "fastText or wink files use their --format)");
  }
  if (h.version != kVersion) {
    return Corrupt(name, "format version " + std::to_string(h.version) +
                             " at offset 8, this "
                             "kenning reads version " +
                             std::to_string(kVersion));
  }
  uint64_t stored_hash = h.header_hash;
  h.header_hash = 0;
  if (HashBytes(&h, sizeof(h)) != stored_hash) {
    return Corrupt(
        name, "header checksum mismatch (bytes 0-" + std::to_string(sizeof(h)) + " are damaged)");
  }
  if (h.header_size != kHeaderSize) {
    return Corrupt(name, "header size " + std::to_string(h.header_size) + " at offset 12");
  }
  if (h.file_size != size) {
    return Corrupt(name, "the header records " + std::to_string(h.file_size) +
                             " bytes but the file has " + std::to_string(size) +
                             (size < h.file_size ? " (truncated)" : " (trailing bytes)"));
  }
  if (h.dim == 0 || h.dim > kMaxDim) {
    return Corrupt(name, "dimension " + std::to_string(h.dim) + " at offset 24 out of range");
  }
  if (h.count > kMaxWords) {
    return Corrupt(name, "word count " + std::to_string(h.count) + " at offset 16 out of range");
  }
  if (h.hash_slots == 0 || (h.hash_slots & (h.hash_slots - 1)) != 0 || h.hash_slots <= h.count) {
    return Corrupt(name, "hash table of " + std::to_string(h.hash_slots) + " slots for " +
                             std::to_string(h.count) + " words (need a power of two > count)");
  }

  std::array<uint64_t, kSectionCount> expected{};
  bool sizes_ok = MulOk(h.count, uint64_t{h.dim} * sizeof(float), &expected[kMatrix]) &&
                  MulOk(h.count, sizeof(float), &expected[kNorms]) &&
                  MulOk(h.count + 1, sizeof(uint64_t), &expected[kWordOffsets]) &&
                  MulOk(h.hash_slots, sizeof(HashSlot), &expected[kHashTable]);
  if (!sizes_ok) return Corrupt(name, "section sizes overflow");
  for (uint32_t s = 0; s < kSectionCount; ++s) {
    const SectionEntry& e = h.sections[s];
    std::string where = std::string(SectionName(s)) + " section at offset " +
                        std::to_string(e.offset) + " (" + std::to_string(e.size) + " bytes)";
    if (e.offset < kHeaderSize || e.offset % kSectionAlignment != 0) {
      return Corrupt(name, where + " is not a 64-byte aligned offset after the header");
    }
    if (e.offset > size || e.size > size - e.offset) {
      return Corrupt(name,
                     where + " runs past the end of the " + std::to_string(size) + "-byte file");
    }
    bool fixed_size = s != kWordBlob && s != kMetadata;
    if (fixed_size && e.size != expected[s]) {
      return Corrupt(name, where + " should be " + std::to_string(expected[s]) + " bytes for " +
                               std::to_string(h.count) + " words of dimension " +
                               std::to_string(h.dim));
    }
  }
  if (h.sections[kMetadata].size > kMaxMetadataBytes) {
    return Corrupt(name, "metadata section of " + std::to_string(h.sections[kMetadata].size) +
                             " bytes is larger than the 1 MiB limit");
  }
  std::array<uint32_t, kSectionCount> order{};
  for (uint32_t s = 0; s < kSectionCount; ++s) order[s] = s;
  std::sort(order.begin(), order.end(),
            [&](uint32_t a, uint32_t b) { return h.sections[a].offset < h.sections[b].offset; });
  for (uint32_t i = 1; i < kSectionCount; ++i) {
    const SectionEntry& prev = h.sections[order[i - 1]];
    if (prev.offset + prev.size > h.sections[order[i]].offset) {
      return Corrupt(name, std::string(SectionName(order[i - 1])) + " and " +
                               std::string(SectionName(order[i])) + " sections overlap at offset " +
                               std::to_string(h.sections[order[i]].offset));
    }
  }

  FileView view;
  view.header = reinterpret_cast<const Header*>(data);
  auto at = [&](uint32_t s) { return data + h.sections[s].offset; };
  view.matrix = reinterpret_cast<const float*>(at(kMatrix));
  view.norms = reinterpret_cast<const float*>(at(kNorms));
  view.word_offsets = reinterpret_cast<const uint64_t*>(at(kWordOffsets));
  view.word_blob = reinterpret_cast<const char*>(at(kWordBlob));
  view.word_blob_size = h.sections[kWordBlob].size;
  view.hash_table = reinterpret_cast<const HashSlot*>(at(kHashTable));
  view.metadata =
      std::string_view(reinterpret_cast<const char*>(at(kMetadata)), h.sections[kMetadata].size);
  if (view.word_offsets[0] != 0 || view.word_offsets[h.count] != view.word_blob_size) {
    return Corrupt(
        name, "word offsets section at offset " + std::to_string(h.sections[kWordOffsets].offset) +
                  " does not span the word blob (first " + std::to_string(view.word_offsets[0]) +
                  ", last " + std::to_string(view.word_offsets[h.count]) + ", blob " +
                  std::to_string(view.word_blob_size) + " bytes)");
  }
  return view;
}

}  // namespace kenning::wordvec::kvec
