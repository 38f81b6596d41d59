// `kenning` runs the light commands itself and hands the others, whole, to
// kenning-full beside it (cli/front/hand_over.cc): the user sees one command.

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include "tests/kenning_binary.h"
#include "tests/ontology/temp_dir.h"

namespace kenning {
namespace {

namespace fs = std::filesystem;

using testing::KenningResult;
using testing::RunCommand;
using testing::RunKenning;

// The subcommand names of a `--help` listing (the lines after "Subcommands:").
std::set<std::string> Listed(const std::string& help) {
  std::set<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool in_list = false;
  while (std::getline(in, line)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_list = true;
      continue;
    }
    if (!in_list || line.size() < 3 || line[0] != ' ') continue;
    std::istringstream words(line);
    std::string name;
    words >> name;
    names.insert(name);
  }
  return names;
}

class FrontTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(testing::KenningBinary())) GTEST_SKIP() << "build kenning first";
  }
  fs::path Full() const { return testing::KenningBinary().parent_path() / "kenning-full"; }
  //! A copy of `kenning` alone in `dir`, without kenning-full beside it.
  static fs::path Alone(const ontology::TempDir& dir) {
    const fs::path alone = dir.path() / "kenning";
    fs::copy_file(testing::KenningBinary(), alone);
    return alone;
  }
};

TEST_F(FrontTest, HelpListsEveryCommandThatKenningFullRuns) {
  KenningResult front = RunKenning("--help");
  ASSERT_EQ(front.exit_code, 0);
  KenningResult full = RunCommand(Full().string() + " --help");
  ASSERT_EQ(full.exit_code, 0);
  const std::set<std::string> listed = Listed(front.out);
  EXPECT_EQ(listed, Listed(full.out));
  for (const char* name : {"serve", "eval", "token", "audit", "vectors", "knowledge", "assess"}) {
    EXPECT_TRUE(listed.contains(name)) << name << " missing from:\n" << front.out;
  }
}

// A full command's own options and help come from kenning-full: kenning
// passes every argument through unparsed.
TEST_F(FrontTest, AFullCommandGetsItsOwnHelpAndErrors) {
  KenningResult help = RunKenning("serve --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--data"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("Usage: kenning serve"), std::string::npos) << help.out;
  KenningResult wrong = RunKenning("eval --no-such-option", true);
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.out.find("--no-such-option"), std::string::npos) << wrong.out;
  EXPECT_NE(wrong.out.find("kenning eval --help"), std::string::npos) << wrong.out;
}

// The light commands run in kenning itself, and a store they write is the
// one the full commands read: a token made by `kenning token create` is
// listed, and the audit chain it extended verifies, through either binary.
TEST_F(FrontTest, LightCommandsShareTheStoreWithTheFullOnes) {
  ontology::TempDir dir;
  const std::string data = (dir.path() / "data").string();
  KenningResult made = RunKenning("token create --data " + data + " --name r7 --role robot");
  ASSERT_EQ(made.exit_code, 0);
  EXPECT_EQ(made.out.rfind("kn_", 0), 0u) << made.out;
  KenningResult listed = RunKenning("token list --data " + data);
  EXPECT_NE(listed.out.find("r7"), std::string::npos) << listed.out;
  EXPECT_EQ(RunKenning("audit verify --data " + data).exit_code, 0);
  EXPECT_EQ(std::system((Full().string() + " audit verify --data " + data + " >/dev/null").c_str()),
            0);
}

// Without kenning-full beside it, a full command says what is missing and
// how to get it, and the light commands still work.
TEST_F(FrontTest, AMissingKenningFullIsNamedWithTheFix) {
  ontology::TempDir dir;
  const fs::path alone = Alone(dir);
  KenningResult served = RunCommand(alone.string() + " serve --data x 2>&1");
  EXPECT_EQ(served.exit_code, 1);
  EXPECT_NE(served.out.find((dir.path() / "kenning-full").string()), std::string::npos)
      << served.out;
  EXPECT_NE(served.out.find("scripts/setup"), std::string::npos) << served.out;
  EXPECT_EQ(std::system((alone.string() + " --help >/dev/null").c_str()), 0);
}

// A light command given a PostgreSQL store is handed to kenning-full, which
// has libpq: without kenning-full beside it, `kenning` names it, for both
// spellings of the option. With --data the same command runs here.
TEST_F(FrontTest, AStoreUriIsHandedToKenningFull) {
  ontology::TempDir dir;
  const fs::path alone = Alone(dir);
  for (const std::string store :
       {"--store postgresql://kenning@/kenning", "--store=postgresql://kenning@/kenning"}) {
    KenningResult verified = RunCommand(alone.string() + " audit verify " + store + " 2>&1");
    EXPECT_EQ(verified.exit_code, 1) << store;
    EXPECT_NE(verified.out.find((dir.path() / "kenning-full").string()), std::string::npos)
        << verified.out;
  }
  const std::string data = (dir.path() / "data").string();
  EXPECT_EQ(std::system((alone.string() + " token create --data " + data +
                         " --role admin --name ops >/dev/null")
                            .c_str()),
            0);
  EXPECT_EQ(std::system((alone.string() + " audit verify --data " + data + " >/dev/null").c_str()),
            0);
}

// What keeps the light commands quick: `kenning` needs none of the libraries
// of the full commands (its ELF NEEDED entries, as the loader reads them).
TEST_F(FrontTest, TheLightBinaryNeedsNoHeavyLibrary) {
  KenningResult elf = RunCommand("readelf -d " + testing::KenningBinary().string() + " 2>&1");
  if (elf.exit_code != 0) GTEST_SKIP() << "readelf is missing (apt-get install binutils)";
  ASSERT_NE(elf.out.find("(NEEDED)"), std::string::npos) << elf.out;
  for (const char* heavy : {"libpq", "libopencv", "libopenblas", "libcurl"}) {
    EXPECT_EQ(elf.out.find(heavy), std::string::npos) << heavy << " in:\n" << elf.out;
  }
}

}  // namespace
}  // namespace kenning
