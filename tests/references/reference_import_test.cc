#include "references/reference_import.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "base/paths.h"
#include "references/npy_reader.h"

namespace kenning::references {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("kenning_import_" + std::to_string(::getpid()) + "_" + name);
}

void Write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// A .npy file as numpy.save writes it, assembled byte by byte: magic, version
// 1.0, little-endian header length, a dict header padded with spaces to a
// 64-byte boundary, then 2 × 2 '<f4' values 1, 2, 3, 4.
TEST(NpyReaderTest, ReadsHandAssembledFile) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }";
  header.append(128 - 10 - header.size() - 1, ' ');  // 10 + 117 + 1 = 128
  header += '\n';
  std::string bytes = "\x93NUMPY";
  bytes += '\x01';
  bytes += '\x00';
  bytes += static_cast<char>(header.size());
  bytes += '\x00';
  bytes += header;
  const float values[4] = {1, 2, 3, 4};
  bytes.append(reinterpret_cast<const char*>(values), sizeof values);
  auto path = TempPath("hand.npy");
  Write(path, bytes);
  StatusOr<search::Matrix> m = ReadNpyFloat32(path);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m->rows(), 2);
  EXPECT_EQ((*m)(1, 0), 3.0f);
  EXPECT_EQ((*m)(0, 1), 2.0f);
  std::filesystem::remove(path);
}

TEST(NpyReaderTest, RejectsOtherDtypesAndTruncation) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (1, 1), }";
  header.append(128 - 10 - header.size() - 1, ' ');  // 10 + 117 + 1 = 128
  header += '\n';
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8) + static_cast<char>(header.size()) +
                      '\x00' + header + std::string(8, '\0');
  auto path = TempPath("f8.npy");
  Write(path, bytes);
  StatusOr<search::Matrix> m = ReadNpyFloat32(path);
  EXPECT_EQ(m.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(m.status().message().find("<f8"), std::string::npos) << m.status().message();

  search::Matrix big = search::Matrix::Ones(10, 4);
  ASSERT_TRUE(WriteNpyFloat32(big, path).ok());
  EXPECT_EQ(ReadNpyFloat32(path)->rows(), 10);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 4);
  EXPECT_EQ(ReadNpyFloat32(path).status().code(), StatusCode::kDataLoss);
  std::filesystem::remove(path);
}

TEST(ReferenceImportTest, CsvWithHeaderAndLabelsGroupsByFirstAppearance) {
  auto csv = TempPath("e.csv"), labels = TempPath("labels.txt");
  Write(csv, "x,y\n1,2\n3,4\n5,6\n");
  Write(labels, "coast\nkitchen\ncoast\n");
  ReferenceImportOptions options;
  options.embedder_name = "robot-cnn";
  options.embedder_version = "v7";
  StatusOr<ReferenceSet> set = ImportReferenceSet(csv, labels, options);
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  ASSERT_EQ(set->environments.size(), 2u);
  EXPECT_EQ(set->environments[0].name, "coast");
  EXPECT_EQ(set->environments[0].embeddings.rows(), 2);
  EXPECT_EQ(set->environments[0].embeddings(1, 1), 6.0f);
  EXPECT_EQ(set->environments[1].embeddings(0, 0), 3.0f);
  EXPECT_EQ(set->dim, 2);
  std::filesystem::remove(csv);
  std::filesystem::remove(labels);
}

TEST(ReferenceImportTest, Errors) {
  auto csv = TempPath("bad.csv"), labels = TempPath("bad_labels.txt");
  ReferenceImportOptions options;
  options.embedder_name = "robot-cnn";
  options.embedder_version = "v7";
  Write(csv, "1,2\n3,x\n");
  Write(labels, "a\nb\n");
  Status s = ImportReferenceSet(csv, labels, options).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find(":2: column 2"), std::string::npos) << s.message();
  Write(csv, "1,2\n3,4,5\n");
  EXPECT_EQ(ImportReferenceSet(csv, labels, options).status().code(), StatusCode::kInvalidArgument);
  Write(csv, "1,2\n3,4\n5,6\n");
  s = ImportReferenceSet(csv, labels, options).status();
  EXPECT_NE(s.message().find("3 rows but"), std::string::npos) << s.message();
  options.embedder_version.clear();
  EXPECT_EQ(ImportReferenceSet(csv, labels, options).status().code(), StatusCode::kInvalidArgument);
  std::filesystem::remove(csv);
  std::filesystem::remove(labels);
}

}  // namespace
}  // namespace kenning::references
