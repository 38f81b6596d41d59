#include "references/reference_import.h"

#include <charconv>
#include <fstream>
#include <map>

#include "references/npy_reader.h"

namespace kenning::references {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// Parses one CSV line; returns the column index of the first bad field or -1.
int ParseRow(std::string_view line, std::vector<float>& out) {
  out.clear();
  int column = 0;
  while (true) {
    size_t comma = line.find(',');
    std::string_view field = Trim(line.substr(0, comma));
    float v = 0;
    auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (field.empty() || ec != std::errc() || end != field.data() + field.size()) return column;
    out.push_back(v);
    ++column;
    if (comma == std::string_view::npos) return -1;
    line.remove_prefix(comma + 1);
  }
}

}  // namespace

StatusOr<search::Matrix> ReadCsvMatrix(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return NotFoundError("cannot open " + path.string());
  std::vector<std::vector<float>> rows;
  std::vector<float> row;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    int bad = ParseRow(line, row);
    if (bad >= 0) {
      if (rows.empty() && line_no == 1) continue;  // header
      return InvalidArgumentError(path.string() + ":" + std::to_string(line_no) + ": column " +
                                  std::to_string(bad + 1) + " is not a number");
    }
    if (!rows.empty() && row.size() != rows.front().size()) {
      return InvalidArgumentError(path.string() + ":" + std::to_string(line_no) + ": " +
                                  std::to_string(row.size()) + " values, expected " +
                                  std::to_string(rows.front().size()));
    }
    rows.push_back(row);
  }
  if (rows.empty()) return InvalidArgumentError(path.string() + " has no rows of numbers");
  search::Matrix out(static_cast<Eigen::Index>(rows.size()),
                     static_cast<Eigen::Index>(rows[0].size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < rows[r].size(); ++c) out(r, c) = rows[r][c];
  }
  return out;
}

StatusOr<std::vector<std::string>> ReadLabels(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return NotFoundError("cannot open " + path.string());
  std::vector<std::string> labels;
  std::string line;
  while (std::getline(in, line)) {
    std::string_view label = Trim(line);
    if (label.empty()) {
      return InvalidArgumentError(path.string() + ":" + std::to_string(labels.size() + 1) +
                                  ": empty label; give one environment name per embedding row");
    }
    labels.emplace_back(label);
  }
  return labels;
}

StatusOr<ReferenceSet> ImportReferenceSet(const std::filesystem::path& embeddings,
                                          const std::filesystem::path& labels_path,
                                          const ReferenceImportOptions& options) {
  if (options.embedder_name.empty() || options.embedder_version.empty()) {
    return InvalidArgumentError(
        "imported embeddings need the embedder name and version that produced them");
  }
  search::Matrix m;
  if (embeddings.extension() == ".npy") {
    KENNING_ASSIGN_OR_RETURN(m, ReadNpyFloat32(embeddings));
  } else {
    KENNING_ASSIGN_OR_RETURN(m, ReadCsvMatrix(embeddings));
  }
  KENNING_ASSIGN_OR_RETURN(std::vector<std::string> labels, ReadLabels(labels_path));
  if (static_cast<Eigen::Index>(labels.size()) != m.rows()) {
    return InvalidArgumentError(embeddings.string() + " has " + std::to_string(m.rows()) +
                                " rows but " + labels_path.string() + " has " +
                                std::to_string(labels.size()) + " labels");
  }
  ReferenceSet set;
  set.embedder_name = options.embedder_name;
  set.embedder_version = options.embedder_version;
  set.dataset = options.dataset.empty() ? embeddings.stem().string() : options.dataset;
  set.dim = static_cast<int>(m.cols());
  std::map<std::string, std::vector<Eigen::Index>> rows_of;
  std::vector<std::string> order;
  for (size_t i = 0; i < labels.size(); ++i) {
    auto [it, inserted] = rows_of.try_emplace(labels[i]);
    if (inserted) order.push_back(labels[i]);
    it->second.push_back(static_cast<Eigen::Index>(i));
  }
  for (const std::string& name : order) {
    ReferenceEnvironment e;
    e.name = name;
    e.phrase = DefaultPhrase(name);
    const auto& rows = rows_of[name];
    e.embeddings.resize(static_cast<Eigen::Index>(rows.size()), m.cols());
    for (size_t r = 0; r < rows.size(); ++r) e.embeddings.row(r) = m.row(rows[r]);
    set.environments.push_back(std::move(e));
  }
  KENNING_RETURN_IF_ERROR(set.Validate());
  if (options.places != nullptr) options.places->Tag(set);
  return set;
}

}  // namespace kenning::references
