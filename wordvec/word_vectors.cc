#include "wordvec/word_vectors.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <utility>

#include "wordvec/mapped_file.h"
#include "wordvec/vector_file_import.h"
#include "wordvec/vector_file_writer.h"

namespace kenning::wordvec {

struct WordVectors::Storage {
  MappedFile file;
  std::vector<uint8_t> image;
};

std::string AsciiLower(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

WordVectors::WordVectors(std::unique_ptr<Storage> storage, kvec::FileView view, VectorFileInfo info)
    : storage_(std::move(storage)), view_(view), info_(std::move(info)) {}
WordVectors::WordVectors(WordVectors&&) noexcept = default;
WordVectors& WordVectors::operator=(WordVectors&&) noexcept = default;
WordVectors::~WordVectors() = default;

StatusOr<WordVectors> WordVectors::FromStorage(std::unique_ptr<Storage> storage,
                                               const uint8_t* data, size_t size, std::string name) {
  KENNING_ASSIGN_OR_RETURN(kvec::FileView view, kvec::ParseFile(data, size, name));
  VectorFileInfo info;
  info.path = name;
  info.format_version = view.header->version;
  info.metadata_json = std::string(view.metadata);
  nlohmann::json meta = nlohmann::json::parse(view.metadata, nullptr, /*allow_exceptions=*/false);
  if (!meta.is_object()) {
    return DataLossError("'" + name + "': the metadata section at offset " +
                         std::to_string(view.header->sections[kvec::kMetadata].offset) +
                         " is not a JSON object; re-create the file with 'kenning vectors import'");
  }
  // Provenance is informational: a member of the wrong type reads as absent
  // (json::value() would throw).
  auto text = [&](const char* key) {
    auto it = meta.find(key);
    return it != meta.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  info.source_file = text("source_file");
  info.source_format = text("source_format");
  info.source_sha256 = text("source_sha256");
  auto bytes = meta.find("source_bytes");
  info.source_bytes =
      bytes != meta.end() && bytes->is_number_unsigned() ? bytes->get<uint64_t>() : 0;
  info.created = text("created");
  return WordVectors(std::move(storage), view, std::move(info));
}

StatusOr<WordVectors> WordVectors::Open(const std::filesystem::path& path) {
  auto storage = std::make_unique<Storage>();
  KENNING_ASSIGN_OR_RETURN(storage->file, MappedFile::Open(path));
  const uint8_t* data = storage->file.data();
  size_t size = storage->file.size();
  return FromStorage(std::move(storage), data, size, path.string());
}

StatusOr<WordVectors> WordVectors::FromImage(std::vector<uint8_t> image, std::string name) {
  auto storage = std::make_unique<Storage>();
  storage->image = std::move(image);
  const uint8_t* data = storage->image.data();
  size_t size = storage->image.size();
  return FromStorage(std::move(storage), data, size, std::move(name));
}

StatusOr<WordVectors> WordVectors::Load(const std::filesystem::path& path, VectorFormat format,
                                        Progress* progress) {
  if (format == VectorFormat::kAuto) {
    KENNING_ASSIGN_OR_RETURN(format, DetectVectorFormat(path));
  }
  if (format == VectorFormat::kNative) return Open(path);
  auto writer = VectorFileWriter::CreateInMemory(path.string());
  KENNING_RETURN_IF_ERROR(WriteVectorSource(path, format, *writer, progress).status());
  return FromImage(writer->TakeImage(), path.string());
}

std::string_view WordVectors::word(size_t index) const {
  uint64_t begin = view_.word_offsets[index];
  uint64_t end = view_.word_offsets[index + 1];
  if (begin > end || end > view_.word_blob_size) return {};
  return std::string_view(view_.word_blob + begin, end - begin);
}

std::optional<size_t> WordVectors::FindExact(std::string_view word) const {
  const uint64_t hash = kvec::HashWord(word);
  const uint64_t slots = view_.header->hash_slots;
  const uint32_t tag = static_cast<uint32_t>(hash >> 32);
  for (uint64_t probe = 0, i = hash & (slots - 1); probe < slots;
       ++probe, i = (i + 1) & (slots - 1)) {
    const kvec::HashSlot& slot = view_.hash_table[i];
    if (slot.index == kvec::kEmptySlot) return std::nullopt;
    if (slot.tag == tag && slot.index < size() && this->word(slot.index) == word) {
      return slot.index;
    }
  }
  return std::nullopt;
}

StatusOr<size_t> WordVectors::Find(std::string_view word) const {
  if (std::optional<size_t> exact = FindExact(word)) return *exact;
  std::string lower = AsciiLower(word);
  if (lower != word) {
    if (std::optional<size_t> folded = FindExact(lower)) return *folded;
  }
  return NotFoundError("'" + std::string(word) + "' is not in the vocabulary of '" + info_.path +
                       "' (" + std::to_string(size()) + " words" +
                       (lower != word ? "; also tried '" + lower + "'" : std::string()) + ")");
}

Status WordVectors::Verify() const {
  auto fail = [&](size_t i, const std::string& what) {
    return DataLossError("'" + info_.path + "': word " + std::to_string(i) + " ('" +
                         std::string(word(i)) + "') " + what +
                         "; re-create the file with 'kenning vectors import'");
  };
  for (size_t i = 0; i < size(); ++i) {
    if (view_.word_offsets[i] >= view_.word_offsets[i + 1] ||
        view_.word_offsets[i + 1] > view_.word_blob_size) {
      return DataLossError("'" + info_.path + "': word offset " + std::to_string(i) +
                           " in the word offsets section is out of order or out of range");
    }
  }
  for (size_t i = 0; i < size(); ++i) {
    if (FindExact(word(i)) != i) return fail(i, "is not found through the hash table");
    auto row = vector(i);
    if (!row.allFinite()) return fail(i, "has a non-finite value");
    double n = std::sqrt(row.cast<double>().squaredNorm());
    if (std::abs(n - norm(i)) > 1e-5 * std::max(1.0, n)) {
      return fail(i, "has stored norm " + std::to_string(norm(i)) + " but its row has " +
                         std::to_string(n));
    }
  }
  return Status::Ok();
}

}  // namespace kenning::wordvec
