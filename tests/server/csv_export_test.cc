// The audit trail's CSV export through real HTTP, opened in a spreadsheet:
// a cell that would be read as a formula is neutralised (OWASP), the rest is
// plain RFC 4180. And /v1/info counts open prompts in the store.
#include <gtest/gtest.h>

#include "tests/ontology/raw_db.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

// The data line of a CSV export of one row (after the header line).
std::string DataLine(const std::string& body) {
  const size_t start = body.find("\r\n");
  EXPECT_NE(start, std::string::npos) << body;
  return body.substr(start + 2);
}

TEST_F(ServerTest, CsvCellsThatASpreadsheetWouldRunAreNeutralised) {
  ontology::AuditEntry entry;
  entry.actor = "=HYPERLINK(\"http://example.com\",\"x\")";
  entry.role = "+1";
  entry.action = "csv.test";
  entry.entity = "-2+3";
  entry.entity_id = "@SUM(A1)";
  entry.outcome = "\t=1";
  entry.details_json = "{\"note\":\"\\r=cmd\"}";
  auto seq = store_->AppendAudit(entry);
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  std::vector<ontology::AuditRecord> rows = AuditRows("csv.test");
  ASSERT_EQ(rows.size(), 1u);
  const ontology::AuditRecord& stored = rows[0];
  ASSERT_EQ(stored.seq, *seq);

  HttpResult r = client().Get("/v1/audit?format=csv&action=csv.test", token("auditor"));
  ASSERT_EQ(r.status, 200) << r.body;
  // Worked out by hand: a leading = + - @ or tab gets an apostrophe inside
  // quotes (quotes doubled); "csv.test" and the JSON object stay as they are.
  const std::string expected = std::to_string(*seq) + "," + stored.time +
                               ",\"'=HYPERLINK(\"\"http://example.com\"\",\"\"x\"\")\""
                               ",\"'+1\",csv.test,\"'-2+3\",\"'@SUM(A1)\",\"'\t=1\","
                               "\"{\"\"note\"\":\"\"\\r=cmd\"\"}\"," +
                               stored.prev_hash + "," + stored.hash + "\r\n";
  EXPECT_EQ(DataLine(r.body), expected);
  // The NDJSON export keeps the exact text.
  HttpResult nd = client().Get("/v1/audit?format=ndjson&action=csv.test", token("auditor"));
  ASSERT_EQ(nd.status, 200);
  EXPECT_EQ(nlohmann::json::parse(nd.body)["actor"], entry.actor);
}

TEST_F(ServerTest, InfoCountsEveryOpenPromptInTheStore) {
  ASSERT_EQ(AssessAt(0.2f, 0.2f).status, 200);  // raises one prompt
  HttpResult one = client().Get("/v1/info", token("robot"));
  ASSERT_EQ(one.status, 200) << one.body;
  EXPECT_EQ(one.json()["counts"]["prompts_open"], 1);
  // 100,001 more pending prompts, written behind the server's back, and one
  // answered prompt that does not count.
  {
    ontology::RawDb db(dir_ / "data" / "kenning.db");
    db.Exec(
        "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 100002) "
        "INSERT INTO feedback_prompts (status, robot, skill, session, dim, embedder, embedding, "
        "p_known, context, created_at) SELECT CASE i WHEN 1 THEN 'answered' ELSE 'pending' END, "
        "'r1', 'default', 's', 2, 'toy-2d', zeroblob(8), 0, '{}', '2026-01-01T00:00:00.000Z' "
        "FROM n");
  }
  HttpResult many = client().Get("/v1/info", token("robot"));
  ASSERT_EQ(many.status, 200) << many.body;
  EXPECT_EQ(many.json()["counts"]["prompts_open"], 100'002);
}

}  // namespace
}  // namespace kenning::testing
