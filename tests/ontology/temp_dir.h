#ifndef KENNING_TESTS_ONTOLOGY_TEMP_DIR_H_
#define KENNING_TESTS_ONTOLOGY_TEMP_DIR_H_

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <memory>
#include <string>

#include "ontology/sqlite_store.h"

namespace kenning::ontology {

//! A fresh folder under the system temp folder, removed with its contents.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "kenning-ont-XXXXXX").string();
    char* made = mkdtemp(pattern.data());
    EXPECT_NE(made, nullptr);
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline const Actor kAlice{"alice", "expert"};
inline const Actor kBob{"bob", "expert"};

//! Opens (creating) DIR/kenning.db, failing the test on error.
inline std::unique_ptr<SqliteStore> OpenStore(const std::filesystem::path& dir,
                                              SqliteStoreOptions options = {}) {
  auto store = SqliteStore::OpenDataDir(dir, std::move(options));
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  return store.ok() ? std::move(store).value() : nullptr;
}

}  // namespace kenning::ontology

#endif  // KENNING_TESTS_ONTOLOGY_TEMP_DIR_H_
