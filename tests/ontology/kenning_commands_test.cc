// Runs the built `kenning` executable's token, audit and knowledge commands.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "ontology/sqlite_store.h"
#include "tests/kenning_binary.h"
#include "tests/ontology/raw_db.h"
#include "tests/ontology/temp_dir.h"

namespace kenning::ontology {
namespace {

using testing::KenningBinary;
using Result = testing::KenningResult;
Result Kenning(const std::string& args) { return testing::RunKenning(args); }

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class KenningCommandsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(KenningBinary())) {
      GTEST_SKIP() << "build the kenning executable first (ninja kenning)";
    }
  }
  std::string Data() const { return "--data " + (dir_.path() / "data").string(); }
  TempDir dir_;
};

TEST_F(KenningCommandsTest, TokenCreatePrintsOnlyTheToken) {
  Result created =
      Kenning("token create " + Data() + " --role robot --name robot-7 --expires-days 3");
  ASSERT_EQ(created.exit_code, 0);
  ASSERT_EQ(created.out.size(), 3u + 43u + 1u) << created.out;  // "kn_" + 43 + "\n"
  EXPECT_EQ(created.out.rfind("kn_", 0), 0u);
  std::string token = created.out.substr(0, created.out.size() - 1);
  {
    auto store = OpenStore(dir_.path() / "data");
    auto verified = store->VerifyToken(token);
    ASSERT_TRUE(verified.ok()) << verified.status().ToString();
    EXPECT_EQ(verified->name, "robot-7");
    EXPECT_EQ(verified->role, Role::kRobot);
    EXPECT_FALSE(verified->expires_at.empty());
  }
  Result listed = Kenning("token list " + Data());
  EXPECT_EQ(listed.exit_code, 0);
  EXPECT_NE(listed.out.find("robot-7"), std::string::npos);
  EXPECT_EQ(listed.out.find(token), std::string::npos);  // never the token text
  EXPECT_EQ(Kenning("token revoke " + Data() + " 1").exit_code, 0);
  EXPECT_EQ(OpenStore(dir_.path() / "data")->VerifyToken(token).status().code(),
            StatusCode::kUnauthenticated);
  EXPECT_EQ(Kenning("token create " + Data() + " --role boss --name x").exit_code, 2);
}

TEST_F(KenningCommandsTest, AuditVerifyFailsAfterTampering) {
  ASSERT_EQ(Kenning("token create " + Data() + " --role expert --name alice").exit_code, 0);
  ASSERT_EQ(Kenning("token create " + Data() + " --role auditor --name carol").exit_code, 0);
  Result ok = Kenning("audit verify " + Data());
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_EQ(ok.out, "ok: 2 rows, hash chain intact\n");

  Result csv = Kenning("audit export " + Data() + " --format csv --action token.create");
  EXPECT_EQ(csv.exit_code, 0);
  EXPECT_EQ(std::count(csv.out.begin(), csv.out.end(), '\n'), 3);  // header + 2 rows
  Result ndjson = Kenning("audit export " + Data() + " --since 2000-01-01 --until 2000-01-02");
  EXPECT_EQ(ndjson.exit_code, 0);
  EXPECT_EQ(ndjson.out, "");
  EXPECT_EQ(Kenning("audit export " + Data() + " --since yesterday").exit_code, 2);

  {
    RawDb raw(dir_.path() / "data" / "kenning.db");
    raw.Exec("DROP TRIGGER audit_log_no_update; UPDATE audit_log SET actor = 'x' WHERE seq = 1");
  }
  Result bad = Kenning("audit verify " + Data());
  EXPECT_EQ(bad.exit_code, 4);  // data loss
  EXPECT_NE(bad.out.find("first bad row 1"), std::string::npos) << bad.out;
  EXPECT_EQ(Kenning("audit verify --data " + (dir_.path() / "missing").string()).exit_code, 3);
}

TEST_F(KenningCommandsTest, KnowledgeExportImportRoundTrips) {
  ASSERT_EQ(Kenning("knowledge seed " + Data()).exit_code, 0);
  ASSERT_EQ(Kenning("knowledge state " + Data() + " 'cannot detect people in forests'").exit_code,
            0);
  EXPECT_EQ(Kenning("knowledge state " + Data() + " 'forests are hard'").exit_code, 2);
  std::filesystem::path a = dir_.path() / "a.json", b = dir_.path() / "b.json";
  ASSERT_EQ(Kenning("knowledge export " + Data() + " " + a.string()).exit_code, 0);
  std::string other = "--data " + (dir_.path() / "other").string();
  ASSERT_EQ(Kenning("knowledge import " + other + " " + a.string()).exit_code, 0);
  ASSERT_EQ(Kenning("knowledge export " + other + " " + b.string()).exit_code, 0);
  EXPECT_EQ(ReadFile(a), ReadFile(b));
  EXPECT_NE(ReadFile(a).find("\"person detection\""), std::string::npos);
  // Importing again without --replace refuses; with it, succeeds.
  EXPECT_NE(Kenning("knowledge import " + other + " " + a.string()).exit_code, 0);
  EXPECT_EQ(Kenning("knowledge import " + other + " --replace " + a.string()).exit_code, 0);
  Result turtle = Kenning("knowledge export " + Data() + " --turtle -");
  EXPECT_EQ(turtle.exit_code, 0);
  EXPECT_NE(turtle.out.find("rdfs:subClassOf"), std::string::npos);
}

}  // namespace
}  // namespace kenning::ontology
