#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ontology/audit_chain.h"
#include "ontology/audit_export.h"
#include "ontology/clock.h"
#include "tests/ontology/store_backends.h"

namespace kenning::ontology {
namespace {

constexpr int kRows = 6;

class AuditTrailTest : public StoreTest {
 protected:
  // A store whose audit trail holds kRows rows appended directly.
  void MakeTrail() {
    auto store = OpenStore();
    for (int i = 1; i <= kRows; ++i) {
      AuditEntry e{i % 2 ? "robot-1" : "alice",
                   i % 2 ? "robot" : "expert",
                   "assess",
                   "robot",
                   "robot-1",
                   "ok",
                   "{\"frame\": " + std::to_string(i) + "}"};
      ASSERT_TRUE(store->AppendAudit(e).ok());
    }
  }

  AuditVerification VerifyAfter(const std::string& tamper_sql) {
    MakeTrail();
    {
      auto raw = Raw();
      raw->AllowAuditTampering();
      raw->Exec(tamper_sql);
    }
    auto store = OpenStore();
    auto result = store->VerifyAudit();
    EXPECT_TRUE(result.ok()) << result.status().ToString();
    return result.ok() ? *result : AuditVerification{};
  }
};

TEST_P(AuditTrailTest, IntactChainVerifies) {
  MakeTrail();
  auto store = OpenStore();
  auto result = store->VerifyAudit();
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result->ok) << result->message;
  EXPECT_EQ(result->rows, kRows);
  EXPECT_FALSE(result->first_bad.has_value());
}

TEST_P(AuditTrailTest, TriggersRefuseUpdateAndDelete) {
  MakeTrail();
  auto raw = Raw();
  EXPECT_TRUE(raw->Fails("UPDATE audit_log SET actor = 'mallory' WHERE seq = 2"));
  EXPECT_TRUE(raw->Fails("DELETE FROM audit_log WHERE seq = 6"));
  EXPECT_TRUE(raw->Fails("DELETE FROM audit_head"));
  EXPECT_EQ(raw->Text("SELECT count(*) FROM audit_log"), std::to_string(kRows));
}

TEST_P(AuditTrailTest, DetectsEditedRow) {
  AuditVerification v =
      VerifyAfter("UPDATE audit_log SET details = '{\"frame\": 99}' WHERE seq = 3");
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.first_bad, 3);
}

TEST_P(AuditTrailTest, DetectsEditedRowWithRecomputedHash) {
  // Rehashing the edited row itself breaks the link from the next row.
  MakeTrail();
  {
    auto raw = Raw();
    raw->AllowAuditTampering();
    AuditRecord r{3,
                  raw->Text("SELECT time FROM audit_log WHERE seq = 3"),
                  "robot-1",
                  "robot",
                  "assess",
                  "robot",
                  "robot-1",
                  "ok",
                  "{\"frame\": 99}",
                  raw->Text("SELECT prev_hash FROM audit_log WHERE seq = 3"),
                  ""};
    raw->Exec("UPDATE audit_log SET details = '{\"frame\": 99}', hash = '" +
              AuditRowHash(r.prev_hash, r) + "' WHERE seq = 3");
  }
  auto v = OpenStore()->VerifyAudit();
  ASSERT_TRUE(v.ok());
  EXPECT_FALSE(v->ok);
  EXPECT_EQ(v->first_bad, 4);
}

TEST_P(AuditTrailTest, DetectsDeletedRow) {
  AuditVerification v = VerifyAfter("DELETE FROM audit_log WHERE seq = 3");
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.first_bad, 3);
  EXPECT_EQ(v.rows, kRows - 1);
}

TEST_P(AuditTrailTest, DetectsReorderedRows) {
  AuditVerification v = VerifyAfter(
      "UPDATE audit_log SET seq = -2 WHERE seq = 2; UPDATE audit_log SET seq = 2 WHERE seq = 4;"
      "UPDATE audit_log SET seq = 4 WHERE seq = -2;");
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.first_bad, 2);
}

TEST_P(AuditTrailTest, DetectsTruncatedTail) {
  AuditVerification v = VerifyAfter("DELETE FROM audit_log WHERE seq >= 5");
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.first_bad, 5);
  EXPECT_NE(v.message.find("missing from the end"), std::string::npos) << v.message;
}

TEST_P(AuditTrailTest, AppendsGroupsInOneTransaction) {
  auto store = OpenStore();
  std::vector<AuditEntry> group(3, AuditEntry{"robot-1", "robot", "assess", "robot", "robot-1"});
  auto seqs = store->AppendAudits(group);
  ASSERT_TRUE(seqs.ok());
  EXPECT_EQ(*seqs, (std::vector<int64_t>{1, 2, 3}));
  // One bad entry refuses the whole group.
  group[1].details_json = "not json";
  EXPECT_EQ(store->AppendAudits(group).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store->VerifyAudit()->rows, 3);
  EXPECT_TRUE(store->VerifyAudit()->ok);
}

TEST_P(AuditTrailTest, DetailsMustBeOneJsonObject) {
  auto store = OpenStore();
  AuditEntry e{"robot-1", "robot", "assess", "robot", "robot-1", "ok"};
  for (const char* bad :
       {"[1, 2]", " 3", "\"text\"", "null", "", "{\"a\": 1", "{\"a\": 1} {}", "{\"a\": [1, 2,]}"}) {
    e.details_json = bad;
    EXPECT_EQ(store->AppendAudit(e).status().code(), StatusCode::kInvalidArgument) << bad;
  }
  // 33 levels: deeper than any row kenning writes.
  e.details_json = std::string(33, '[') + std::string(33, ']');
  e.details_json = "{\"a\": " + e.details_json.substr(1, 64) + "}";
  EXPECT_EQ(store->AppendAudit(e).status().code(), StatusCode::kInvalidArgument);
  for (const char* good : {"{}", " \n{\"frame\": 3, \"terms\": [{\"e\": \"forest\"}]} "}) {
    e.details_json = good;
    EXPECT_TRUE(store->AppendAudit(e).ok()) << good;
  }
  // Only the two good rows are in the chain, and it verifies.
  EXPECT_EQ(store->VerifyAudit()->rows, 2);
  EXPECT_TRUE(store->VerifyAudit()->ok);
}

TEST_P(AuditTrailTest, RecordsEditsWithBeforeAndAfter) {
  auto store = OpenStore();
  StatementDraft d;
  d.concept_text = "nature";
  auto s = store->CreateStatement(d, kAlice);
  ASSERT_TRUE(s.ok());
  d.concept_text = "forests";
  ASSERT_TRUE(store->UpdateStatement(s->id, 1, d, kBob).ok());
  std::vector<AuditRecord> rows;
  ASSERT_TRUE(store
                  ->QueryAudit({.action = "statement.update"},
                               [&](const AuditRecord& r) {
                                 rows.push_back(r);
                                 return true;
                               })
                  .ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].actor, "bob");
  EXPECT_EQ(rows[0].role, "expert");
  EXPECT_EQ(rows[0].entity, "statement");
  EXPECT_EQ(rows[0].entity_id, std::to_string(s->id));
  auto details = nlohmann::json::parse(rows[0].details_json);
  EXPECT_EQ(details["before"]["concept"], "nature");
  EXPECT_EQ(details["after"]["concept"], "forests");
  EXPECT_EQ(details["after"]["version"], 2);
  // Time is UTC ISO-8601 with milliseconds.
  EXPECT_TRUE(ParseUtcMillis(rows[0].time).ok());
  EXPECT_EQ(rows[0].time.size(), std::string("2024-01-01T00:00:00.000Z").size());
}

TEST_P(AuditTrailTest, FiltersByTimeActorActionAndEntity) {
  int64_t now = *ParseUtcMillis("2024-03-01T10:00:00Z");
  auto store = OpenStore([&] { return now; });
  const int64_t kHour = 3600 * 1000;
  ASSERT_TRUE(store->AppendAudit({"robot-1", "robot", "assess", "robot", "r1", "ok", "{}"}).ok());
  now += kHour;
  ASSERT_TRUE(store->AppendAudit({"alice", "expert", "statement.create", "statement", "1"}).ok());
  now += kHour;
  ASSERT_TRUE(store->AppendAudit({"alice", "expert", "statement.update", "statement", "1"}).ok());
  ASSERT_TRUE(store->AppendAudit({"robot-2", "robot", "assess", "robot", "r2", "ok", "{}"}).ok());
  auto seqs = [&](const AuditFilter& f) {
    std::vector<int64_t> out;
    EXPECT_TRUE(store
                    ->QueryAudit(f,
                                 [&](const AuditRecord& r) {
                                   out.push_back(r.seq);
                                   return true;
                                 })
                    .ok());
    return out;
  };
  using V = std::vector<int64_t>;
  EXPECT_EQ(seqs({}), (V{1, 2, 3, 4}));
  EXPECT_EQ(seqs({.since = "2024-03-01T11:00:00.000Z"}), (V{2, 3, 4}));
  EXPECT_EQ(seqs({.until = "2024-03-01T11:00:00.000Z"}), (V{1}));
  EXPECT_EQ(seqs({.actor = "alice"}), (V{2, 3}));
  EXPECT_EQ(seqs({.action = "statement."}), (V{2, 3}));
  EXPECT_EQ(seqs({.action = "statement"}), V{});
  EXPECT_EQ(seqs({.entity = "robot"}), (V{1, 4}));
  EXPECT_EQ(seqs({.entity = "robot", .entity_id = "r2"}), (V{4}));
  EXPECT_EQ(seqs({.after_seq = 2, .limit = 1}), (V{3}));
  EXPECT_EQ(store->AppendAudit({"x", "robot", "assess", "robot", "", "ok", "[1]"}).status().code(),
            StatusCode::kInvalidArgument);
}

TEST_P(AuditTrailTest, ExportsNdjsonAndCsvRowByRow) {
  auto store = OpenStore();
  ASSERT_TRUE(store
                  ->AppendAudit({"alice", "expert", "note", "x", "1", "ok",
                                 R"({"text": "a, \"quoted\"\nline"})"})
                  .ok());
  ASSERT_TRUE(store->AppendAudit({"bob", "expert", "note", "x", "2", "ok", "{}"}).ok());
  std::vector<std::string> lines;
  auto collect = [&](std::string_view line) {
    lines.emplace_back(line);
    return true;
  };
  ASSERT_TRUE(ExportAudit(*store, {}, AuditFormat::kNdjson, collect).ok());
  ASSERT_EQ(lines.size(), 2u);
  auto first = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(first["seq"], 1);
  EXPECT_EQ(first["actor"], "alice");
  EXPECT_EQ(first["details"]["text"], "a, \"quoted\"\nline");
  EXPECT_EQ(first["hash"].get<std::string>().size(), 64u);
  EXPECT_EQ(lines[0].back(), '\n');
  EXPECT_EQ(lines[0].find('\n'), lines[0].size() - 1);  // one line per row

  lines.clear();
  ASSERT_TRUE(ExportAudit(*store, {}, AuditFormat::kCsv, collect).ok());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "seq,time,actor,role,action,entity,entity_id,outcome,details,prev_hash,hash\r\n");
  EXPECT_NE(lines[1].find(R"(,"{""text"": ""a, \""quoted\""\nline""}",)"), std::string::npos)
      << lines[1];

  lines.clear();
  ASSERT_TRUE(ExportAudit(*store, {}, AuditFormat::kNdjson, [&](std::string_view line) {
                lines.emplace_back(line);
                return false;  // stop after the first row
              }).ok());
  EXPECT_EQ(lines.size(), 1u);
}

KENNING_STORE_TESTS(AuditTrailTest);

}  // namespace
}  // namespace kenning::ontology
