#ifndef KENNING_TESTS_ONTOLOGY_RAW_DB_H_
#define KENNING_TESTS_ONTOLOGY_RAW_DB_H_

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <map>
#include <string>

namespace kenning::ontology {

// Raw SQLite handle for building and inspecting files behind the store's back.
class RawDb {
 public:
  explicit RawDb(const std::filesystem::path& path) {
    EXPECT_EQ(sqlite3_open(path.c_str(), &db_), SQLITE_OK);
  }
  ~RawDb() { sqlite3_close(db_); }
  //! Runs SQL, failing the test on error.
  void Exec(const std::string& sql) {
    char* error = nullptr;
    ASSERT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK)
        << (error ? error : "") << " in " << sql;
  }
  //! Runs SQL and returns SQLite's result code (for statements meant to fail).
  int TryExec(const std::string& sql) {
    return sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr);
  }
  //! The first column of the first row as text ("" when none).
  std::string Text(const std::string& sql) {
    sqlite3_stmt* stmt = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sql;
    std::string out;
    if (sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_text(stmt, 0) != nullptr) {
      out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    }
    sqlite3_finalize(stmt);
    return out;
  }
  // "name type notnull dflt pk" per column of every table, keyed by table.
  std::map<std::string, std::string> Columns() {
    std::map<std::string, std::string> out;
    sqlite3_stmt* tables = nullptr;
    sqlite3_prepare_v2(db_, "SELECT name FROM sqlite_master WHERE type = 'table'", -1, &tables,
                       nullptr);
    while (sqlite3_step(tables) == SQLITE_ROW) {
      std::string table = reinterpret_cast<const char*>(sqlite3_column_text(tables, 0));
      sqlite3_stmt* info = nullptr;
      sqlite3_prepare_v2(db_, ("PRAGMA table_info(" + table + ")").c_str(), -1, &info, nullptr);
      while (sqlite3_step(info) == SQLITE_ROW) {
        for (int c = 1; c <= 5; ++c) {
          const unsigned char* v = sqlite3_column_text(info, c);
          out[table] += (v ? reinterpret_cast<const char*>(v) : "null") + std::string(" ");
        }
        out[table] += "; ";
      }
      sqlite3_finalize(info);
    }
    sqlite3_finalize(tables);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

}  // namespace kenning::ontology

#endif  // KENNING_TESTS_ONTOLOGY_RAW_DB_H_
