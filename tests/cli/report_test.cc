// `kenning report` on a store a real drive filled: `kenning demo
// --self-start --data DIR` (office then kitchen, twice, a simulated human
// answering), then the report of its robot. What the report lists is counted
// against the demo's own per-frame JSON; then the trail is tampered with.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "base/paths.h"
#include "ontology/sqlite_store.h"
#include "tests/cli/scene15_references.h"
#include "tests/kenning_binary.h"
#include "tests/ontology/temp_dir.h"

namespace kenning {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Rows of the table with id `id` (the rows the report writes as <tr><td>).
int TableRows(const std::string& html, const std::string& id) {
  const size_t start = html.find("<table id=\"" + id + "\">");
  if (start == std::string::npos) return -1;
  const size_t end = html.find("</table>", start);
  int rows = 0;
  for (size_t at = html.find("<tr><td>", start); at < end; at = html.find("<tr><td>", at + 1)) {
    ++rows;
  }
  return rows;
}

// The frames the assistance table's runs cover, summed.
int StopFrames(const std::string& html) {
  const size_t start = html.find("<table id=\"assistance\">");
  const size_t end = html.find("</table>", start);
  int frames = 0;
  const std::string tag = "<span class=\"frames\">";
  for (size_t at = html.find(tag, start); at < end; at = html.find(tag, at + 1)) {
    frames += std::atoi(html.c_str() + at + tag.size());
  }
  return frames;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ReportCommandTest, ADriveIsReportedCompletelyAndATamperedTrailIsFlagged) {
  if (!fs::exists(testing::KenningBinary())) GTEST_SKIP() << "build kenning first";
  const auto train = FindSharedData("datasets/scene15/train");
  if (!train || !FindSharedData("datasets/scene15/test") ||
      !FindSharedData("models/mobilenetv2-12-int8.onnx")) {
    GTEST_SKIP() << "no shared scene15 data or MobileNetV2 model (../shared)";
  }
  const fs::path refs = testing::Scene15References(*train);
  ASSERT_FALSE(refs.empty());
  ontology::TempDir dir;
  const fs::path data = dir.path() / "data", demo = dir.path() / "demo.json",
                 html_file = dir.path() / "report.html";
  testing::KenningResult drive = testing::RunKenning(
      "demo --self-start --data " + data.string() + " --references " + refs.string() +
      " --embedder mobilenetv2 --vectors " KENNING_SOURCE_DIR
      "/var/vectors/wink-100d.kvec --json " +
      demo.string());
  ASSERT_EQ(drive.exit_code, 0) << drive.out;
  const json frames = json::parse(ReadAll(demo))["frames"];
  ASSERT_EQ(frames.size(), 60u);
  std::set<int64_t> prompts;
  int assistance = 0;
  for (const json& f : frames) {
    if (f["action"] == "ask_human") prompts.insert(f["prompt_id"].get<int64_t>());
    assistance += f["action"] == "request_assistance" ? 1 : 0;
  }
  ASSERT_GT(assistance, 0) << "the kitchen, answered not competent, stops the robot";

  // A comment with markup, answered through the store: the report shows it
  // as text.
  {
    auto store = ontology::SqliteStore::OpenExistingDataDir(data);
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    ontology::PromptDraft draft;
    draft.robot = "demo-robot";
    draft.session = "demo-pass-2";
    draft.embedding = {1.0f, 2.0f};
    auto p = (*store)->CreatePrompt(draft, {"demo-robot", "robot"});
    ASSERT_TRUE(p.ok());
    ASSERT_TRUE(
        (*store)
            ->AnswerPrompt(p->id, {false, "<script>alert('x')</script>"}, {"alice", "expert"})
            .ok());
    prompts.insert(p->id);
  }

  testing::KenningResult r = testing::RunKenning(
      "report --data " + data.string() + " --robot demo-robot -o " + html_file.string(), true);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string html = ReadAll(html_file);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // Self-contained: nothing is fetched and nothing runs.
  for (const char* outside : {"http://", "https://", "<script", "<link", " src="}) {
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  }
  EXPECT_NE(html.find("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("Verified: the hash chain"), std::string::npos);
  // Every prompt the drive raised (and the one answered above), every stop.
  EXPECT_EQ(TableRows(html, "prompts"), static_cast<int>(prompts.size()));
  // Runs of stops for one reason are one row each; together they are every stop.
  EXPECT_EQ(StopFrames(html), assistance);
  EXPECT_GE(TableRows(html, "assistance"), 1);
  EXPECT_LE(TableRows(html, "assistance"), assistance);
  EXPECT_EQ(Count(html, "class=\"session\""), 2) << "demo-pass-1 and demo-pass-2";
  EXPECT_EQ(Count(html, "<svg class=\"timeline\""), 2);
  EXPECT_EQ(TableRows(html, "versions"), 1) << "one set of versions for the whole drive";
  EXPECT_NE(html.find("60 in 2 sessions"), std::string::npos);

  // A period with nothing in it is an error naming the options.
  testing::KenningResult empty = testing::RunKenning(
      "report --data " + data.string() + " --robot demo-robot --since 2999-01-01 -o " +
          (dir.path() / "none.html").string(),
      true);
  EXPECT_EQ(empty.exit_code, 3) << empty.out;
  EXPECT_NE(empty.out.find("--since"), std::string::npos) << empty.out;

  // One assessment row changed after the fact (by someone who can drop the
  // table's append-only trigger): the report says the chain is broken, and
  // the command fails (exit 4, data loss).
  const std::string sql =
      "sqlite3 " + (data / "kenning.db").string() +
      " \"DROP TRIGGER audit_log_no_update; UPDATE audit_log SET details = replace(details, "
      "'request_assistance', 'continue') WHERE seq = (SELECT max(seq) FROM "
      "audit_log WHERE action = 'assess')\"";
  ASSERT_EQ(std::system(sql.c_str()), 0) << sql;
  testing::KenningResult tampered = testing::RunKenning(
      "report --data " + data.string() + " --robot demo-robot -o " + html_file.string(), true);
  EXPECT_EQ(tampered.exit_code, 4) << tampered.out;
  EXPECT_NE(ReadAll(html_file).find("FAILED at row"), std::string::npos);
}

}  // namespace
}  // namespace kenning
