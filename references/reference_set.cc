#include "references/reference_set.h"

#include <bit>
#include <cstring>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "base/paths.h"
#include "base/sha256.h"

namespace kenning::references {
namespace {

constexpr char kMagic[8] = {'K', 'N', 'R', 'E', 'F', 'S', 0x00, 0x01};
constexpr size_t kDigestSize = 32;
static_assert(std::endian::native == std::endian::little, "reference files are little-endian");

nlohmann::json HeaderJson(const ReferenceSet& set) {
  nlohmann::json envs = nlohmann::json::array();
  for (const ReferenceEnvironment& e : set.environments) {
    envs.push_back({{"name", e.name},
                    {"phrase", e.phrase},
                    {"aliases", e.aliases},
                    {"kind", SceneKindName(e.kind)},
                    {"rows", e.embeddings.rows()},
                    {"image_paths", e.image_paths}});
  }
  return {{"embedder", {{"name", set.embedder_name}, {"version", set.embedder_version}}},
          {"dataset", set.dataset},
          {"dim", set.dim},
          {"environments", envs}};
}

SceneKind KindFromName(const std::string& s) {
  if (s == "indoor") return SceneKind::kIndoor;
  if (s == "outdoor") return SceneKind::kOutdoor;
  return SceneKind::kUnknown;
}

}  // namespace

std::string_view SceneKindName(SceneKind kind) {
  switch (kind) {
    case SceneKind::kIndoor: return "indoor";
    case SceneKind::kOutdoor: return "outdoor";
    default: return "unknown";
  }
}

int64_t ReferenceSet::image_count() const {
  int64_t n = 0;
  for (const auto& e : environments) n += e.embeddings.rows();
  return n;
}

search::Matrix ReferenceSet::Stacked() const {
  search::Matrix out(image_count(), dim);
  Eigen::Index row = 0;
  for (const auto& e : environments) {
    out.middleRows(row, e.embeddings.rows()) = e.embeddings;
    row += e.embeddings.rows();
  }
  return out;
}

std::vector<int> ReferenceSet::RowEnvironments() const {
  std::vector<int> out;
  out.reserve(image_count());
  for (size_t i = 0; i < environments.size(); ++i) {
    out.insert(out.end(), environments[i].embeddings.rows(), static_cast<int>(i));
  }
  return out;
}

const ReferenceEnvironment* ReferenceSet::Find(std::string_view name) const {
  for (const auto& e : environments) {
    if (e.name == name) return &e;
    for (const auto& a : e.aliases) {
      if (a == name) return &e;
    }
  }
  return nullptr;
}

Status ReferenceSet::Validate() const {
  if (dim <= 0) return InvalidArgumentError("reference set has dimension " + std::to_string(dim));
  std::set<std::string> names;
  for (const auto& e : environments) {
    if (e.name.empty()) return InvalidArgumentError("a reference environment has an empty name");
    if (!names.insert(e.name).second) {
      return InvalidArgumentError("reference environment '" + e.name + "' appears twice");
    }
    if (e.embeddings.cols() != dim) {
      return InvalidArgumentError("environment '" + e.name + "' has " +
                                  std::to_string(e.embeddings.cols()) + "-d embeddings, expected " +
                                  std::to_string(dim));
    }
    if (!e.embeddings.allFinite()) {
      return InvalidArgumentError("environment '" + e.name + "' has NaN or infinite values");
    }
    if (!e.image_paths.empty() &&
        static_cast<Eigen::Index>(e.image_paths.size()) != e.embeddings.rows()) {
      return InvalidArgumentError("environment '" + e.name + "' has " +
                                  std::to_string(e.image_paths.size()) + " image paths for " +
                                  std::to_string(e.embeddings.rows()) + " embeddings");
    }
  }
  return Status::Ok();
}

Status SaveReferenceSet(const ReferenceSet& set, const std::filesystem::path& path) {
  KENNING_RETURN_IF_ERROR(set.Validate());
  std::string header = HeaderJson(set).dump();
  std::string bytes(kMagic, sizeof kMagic);
  uint64_t length = header.size();
  bytes.append(reinterpret_cast<const char*>(&length), sizeof length);
  bytes += header;
  for (const auto& e : set.environments) {
    bytes.append(reinterpret_cast<const char*>(e.embeddings.data()),
                 static_cast<size_t>(e.embeddings.size()) * sizeof(float));
  }
  Sha256 sha;
  sha.Update(bytes);
  Sha256Digest digest = sha.Final();
  bytes.append(reinterpret_cast<const char*>(digest.data()), digest.size());

  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return NotFoundError("cannot write " + tmp.string() + " (does the folder exist?)");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) return InternalError("writing " + tmp.string() + " failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return InternalError("cannot rename " + tmp.string() + ": " + ec.message());
  return Status::Ok();
}

StatusOr<ReferenceSet> LoadReferenceSet(const std::filesystem::path& path) {
  const std::optional<std::string> read = ReadWholeFile(path);
  if (!read) return NotFoundError("cannot open reference file " + path.string());
  const std::string& bytes = *read;
  const std::string where = "reference file " + path.string();
  if (bytes.size() < sizeof kMagic + 8 + kDigestSize ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return DataLossError(where + " is not a kenning reference file (bad magic or too short)");
  }
  Sha256 sha;
  sha.Update(bytes.data(), bytes.size() - kDigestSize);
  Sha256Digest digest = sha.Final();
  if (std::memcmp(digest.data(), bytes.data() + bytes.size() - kDigestSize, kDigestSize) != 0) {
    return DataLossError(where + " is corrupt (checksum mismatch); rebuild it");
  }
  uint64_t length = 0;
  std::memcpy(&length, bytes.data() + sizeof kMagic, sizeof length);
  const size_t header_at = sizeof kMagic + sizeof length;
  if (length > bytes.size() - header_at - kDigestSize) {
    return DataLossError(where + " has a header length past the end of the file");
  }
  nlohmann::json h = nlohmann::json::parse(bytes.substr(header_at, length), nullptr, false);
  if (h.is_discarded()) return DataLossError(where + " has an unreadable header");
  ReferenceSet set;
  size_t at = header_at + length;
  const size_t data_end = bytes.size() - kDigestSize;
  try {
    set.embedder_name = h.at("embedder").at("name").get<std::string>();
    set.embedder_version = h.at("embedder").at("version").get<std::string>();
    set.dataset = h.at("dataset").get<std::string>();
    set.dim = h.at("dim").get<int>();
    for (const auto& je : h.at("environments")) {
      ReferenceEnvironment e;
      e.name = je.at("name").get<std::string>();
      e.phrase = je.at("phrase").get<std::string>();
      e.aliases = je.at("aliases").get<std::vector<std::string>>();
      e.kind = KindFromName(je.at("kind").get<std::string>());
      e.image_paths = je.at("image_paths").get<std::vector<std::string>>();
      const int64_t rows = je.at("rows").get<int64_t>();
      const size_t need = static_cast<size_t>(rows) * static_cast<size_t>(set.dim) * sizeof(float);
      if (rows < 0 || set.dim <= 0 || need > data_end - at) {
        return DataLossError(where + " is truncated in environment '" + e.name + "'");
      }
      e.embeddings.resize(rows, set.dim);
      std::memcpy(e.embeddings.data(), bytes.data() + at, need);
      at += need;
      set.environments.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& e) {
    return DataLossError(where + " has a malformed header: " + e.what());
  }
  if (at != data_end) return DataLossError(where + " has trailing bytes after the embeddings");
  Status valid = set.Validate();
  if (!valid.ok()) return DataLossError(where + ": " + valid.message());
  return set;
}

}  // namespace kenning::references
