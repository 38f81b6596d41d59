// The built `kenning` executable's token, audit and knowledge commands on a
// PostgreSQL store (--store), and the errors of naming the store wrongly.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/kenning_binary.h"
#include "tests/ontology/store_backends.h"

namespace kenning::ontology {
namespace {

using Result = testing::KenningResult;

class KenningStoreFlagTest : public StoreTest {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(testing::KenningBinary())) {
      GTEST_SKIP() << "build the kenning executable first (ninja kenning)";
    }
    StoreTest::SetUp();
  }
  //! `kenning COMMAND --store URI ARGS` on this test's database; its stdout
  //! (and stderr after it, with `with_stderr`).
  Result Kenning(const std::string& command, const std::string& args = "",
                 bool with_stderr = true) {
    return testing::RunKenning(command + " --store '" + location() + "' " + args, with_stderr);
  }
};

TEST_P(KenningStoreFlagTest, TokenAuditAndKnowledgeCommandsUseThePostgresStore) {
  Result created = Kenning("token create", "--role admin --name ops", false);
  ASSERT_EQ(created.exit_code, 0) << created.out;
  const std::string token = created.out.substr(0, created.out.find('\n'));
  ASSERT_EQ(token.size(), 3u + 43u) << created.out;  // "kn_" + 43 characters
  auto store = OpenStore();
  auto verified = store->VerifyToken(token);
  ASSERT_TRUE(verified.ok()) << verified.status().ToString();
  EXPECT_EQ(verified->name, "ops");
  EXPECT_EQ(verified->role, Role::kAdmin);

  Result stated = Kenning("knowledge state", "'not competent in forests'");
  ASSERT_EQ(stated.exit_code, 0) << stated.out;
  auto statements = store->ListStatements({});
  ASSERT_EQ(statements->size(), 1u);
  EXPECT_EQ((*statements)[0].concept_text, "forests");
  EXPECT_EQ((*statements)[0].polarity, Polarity::kNotCompetent);

  Result listed = Kenning("token list");
  EXPECT_EQ(listed.exit_code, 0) << listed.out;
  EXPECT_NE(listed.out.find("ops"), std::string::npos) << listed.out;
  // token.create and statement.create.
  Result audit = Kenning("audit verify");
  EXPECT_EQ(audit.exit_code, 0) << audit.out;
  EXPECT_NE(audit.out.find("ok: 2 rows"), std::string::npos) << audit.out;
}

TEST_P(KenningStoreFlagTest, NamingTheStoreWronglyIsAClearError) {
  Result both = Kenning("token list", "--data /tmp/kenning-unused");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.out.find("excludes"), std::string::npos) << both.out;
  Result folder = testing::RunKenning("audit verify --store /var/lib/kenning", true);
  EXPECT_EQ(folder.exit_code, 2);
  EXPECT_NE(folder.out.find("--store takes a PostgreSQL URI"), std::string::npos) << folder.out;
  Result neither = testing::RunKenning("token list", true);
  EXPECT_EQ(neither.exit_code, 2);
  EXPECT_NE(neither.out.find("--data DIR (SQLite) or --store"), std::string::npos) << neither.out;
}

INSTANTIATE_TEST_SUITE_P(Backends, KenningStoreFlagTest, ::testing::Values(Backend::kPostgres),
                         BackendName);

}  // namespace
}  // namespace kenning::ontology
