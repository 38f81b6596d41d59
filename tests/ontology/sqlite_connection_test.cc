#include "ontology/sqlite_connection.h"

#include <gtest/gtest.h>

#include "tests/ontology/temp_dir.h"

namespace kenning::ontology {
namespace {

std::unique_ptr<SqliteConnection> Table(const TempDir& dir) {
  auto db = SqliteConnection::Open(dir.path() / "t.db", false, 1000);
  EXPECT_TRUE(db.ok()) << db.status().ToString();
  if (!db.ok()) return nullptr;
  EXPECT_TRUE((*db)->Exec("CREATE TABLE t (k INTEGER PRIMARY KEY, v TEXT)").ok());
  return std::move(*db);
}

// A cached statement comes back reset with its bindings cleared: a second
// use that binds nothing inserts NULL, not the first use's value.
TEST(SqliteConnectionTest, CachedStatementsComeBackResetAndUnbound) {
  TempDir dir;
  auto db = Table(dir);
  ASSERT_NE(db, nullptr);
  const char* insert = "INSERT INTO t (k, v) VALUES (?, ?)";
  for (int k = 1; k <= 3; ++k) {
    auto stmt = db->PrepareCached(insert);
    ASSERT_TRUE(stmt.ok());
    stmt->Bind(1, k);
    if (k < 3) stmt->Bind(2, "row " + std::to_string(k));
    ASSERT_TRUE(stmt->Run().ok());
  }
  auto read = db->Prepare("SELECT k, v FROM t ORDER BY k");
  ASSERT_TRUE(read.ok());
  std::vector<std::string> rows;
  while (*read->Step()) {
    rows.push_back(std::to_string(read->Int(0)) + "=" + (read->IsNull(1) ? "null" : read->Text(1)));
  }
  EXPECT_EQ(rows, (std::vector<std::string>{"1=row 1", "2=row 2", "3=null"}));
}

// A cached statement in use (a query being stepped) is not handed out a
// second time: the nested use gets its own statement, and both read every
// row.
TEST(SqliteConnectionTest, NestedUsesOfOneCachedStatementDoNotShareIt) {
  TempDir dir;
  auto db = Table(dir);
  ASSERT_NE(db, nullptr);
  ASSERT_TRUE(db->Exec("INSERT INTO t (k, v) VALUES (1, 'a'), (2, 'b')").ok());
  const char* select = "SELECT k FROM t ORDER BY k";
  auto outer = db->PrepareCached(select);
  ASSERT_TRUE(outer.ok());
  int pairs = 0;
  while (*outer->Step()) {
    auto inner = db->PrepareCached(select);
    ASSERT_TRUE(inner.ok());
    while (*inner->Step()) ++pairs;
  }
  EXPECT_EQ(pairs, 4);
  {  // a use given up after one row
    auto partial = db->PrepareCached(select);
    ASSERT_TRUE(partial.ok());
    ASSERT_TRUE(*partial->Step());
  }
  // The next use starts from the first row again.
  auto again = db->PrepareCached(select);
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE(*again->Step());
  EXPECT_EQ(again->Int(0), 1);
}

TEST(SqliteConnectionTest, CachedStatementWithBadSqlSaysWhat) {
  TempDir dir;
  auto db = Table(dir);
  ASSERT_NE(db, nullptr);
  auto stmt = db->PrepareCached("SELECT nope FROM t");
  ASSERT_FALSE(stmt.ok());
  EXPECT_NE(stmt.status().message().find("preparing 'SELECT nope FROM t'"), std::string::npos)
      << stmt.status().ToString();
}

}  // namespace
}  // namespace kenning::ontology
