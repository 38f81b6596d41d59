// GET /v1/audit (paged JSON, streamed ndjson/csv), /v1/audit/verify and the
// token routes, over HTTP in the toy world (tests/server/server_fixture.h).
#include <gtest/gtest.h>

#include <sstream>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

std::vector<std::string> Lines(const std::string& body) {
  std::vector<std::string> out;
  std::istringstream in(body);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

class AuditApiTest : public ServerTest {
 protected:
  // `n` rows written straight to the store, as assessments would be.
  void AppendRows(int n) {
    std::vector<ontology::AuditEntry> entries;
    for (int i = 0; i < n; ++i) {
      ontology::AuditEntry e;
      e.actor = "r1";
      e.role = "robot";
      e.action = "assess";
      e.entity = "robot";
      e.entity_id = "bulk";
      e.details_json = "{\"i\": " + std::to_string(i) + "}";
      entries.push_back(e);
    }
    ASSERT_TRUE(store_->AppendAudits(entries).ok());
  }
  int64_t TotalRows() {
    HttpResult v = client().Get("/v1/audit/verify", token("auditor"));
    EXPECT_EQ(v.status, 200) << v.body;
    return v.json()["rows"].get<int64_t>();
  }
};

TEST_F(AuditApiTest, JsonPagesWalkEveryRowOnceInOrder) {
  AppendRows(7);
  const int64_t total = TotalRows();
  ASSERT_GE(total, 11);  // 4 fixture tokens + 7
  std::vector<int64_t> seqs;
  std::string next = "0";
  int pages = 0;
  while (true) {
    HttpResult r = client().Get("/v1/audit?limit=3&after_seq=" + next, token("auditor"));
    ASSERT_EQ(r.status, 200) << r.body;
    ++pages;
    json j = r.json();
    ASSERT_LE(j["rows"].size(), 3u);
    for (const json& row : j["rows"]) {
      seqs.push_back(row["seq"]);
      for (const char* f : {"time", "actor", "role", "action", "entity", "entity_id", "outcome",
                            "details", "hash"}) {
        EXPECT_TRUE(row.contains(f)) << f;
      }
      EXPECT_TRUE(row["details"].is_object());
    }
    if (j["next_after_seq"].is_null()) break;
    EXPECT_EQ(j["next_after_seq"], seqs.back());
    next = std::to_string(j["next_after_seq"].get<int64_t>());
  }
  ASSERT_EQ(static_cast<int64_t>(seqs.size()), total);
  for (size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], static_cast<int64_t>(i) + 1);
  EXPECT_EQ(pages, static_cast<int>((total + 2) / 3));
}

TEST_F(AuditApiTest, FiltersByActorActionEntityAndTime) {
  ASSERT_EQ(
      client().Post("/v1/tokens", {{"name", "robot-7"}, {"role", "robot"}}, token("admin")).status,
      201);
  json created = client().Get("/v1/audit?action=token.create&actor=root", token("auditor")).json();
  ASSERT_EQ(created["rows"].size(), 1u) << created.dump();
  EXPECT_EQ(created["rows"][0]["details"]["name"], "robot-7");
  EXPECT_EQ(created["rows"][0]["role"], "admin");
  // A prefix ending in '.' matches the family.
  json family = client().Get("/v1/audit?action=token.", token("auditor")).json();
  EXPECT_EQ(family["rows"].size(), 5u);  // the fixture's four and robot-7
  const std::string id = created["rows"][0]["entity_id"];
  json by_id = client().Get("/v1/audit?entity=token&entity_id=" + id, token("auditor")).json();
  ASSERT_EQ(by_id["rows"].size(), 1u);
  // Dates are normalised: a day bound compares with the stored milliseconds.
  EXPECT_EQ(client().Get("/v1/audit?until=2000-01-01", token("auditor")).json()["rows"].size(), 0u);
  EXPECT_EQ(client().Get("/v1/audit?since=2000-01-01T00:00Z", token("auditor")).json()["rows"],
            client().Get("/v1/audit", token("auditor")).json()["rows"]);
  EXPECT_EQ(client().Get("/v1/audit?since=2999-01-01", token("auditor")).json()["rows"].size(), 0u);
}

TEST_F(AuditApiTest, AssessmentRowsAppearOnceFlushed) {
  ASSERT_EQ(AssessAt(0.2f, 0.2f).status, 200);
  ASSERT_TRUE(api_->state().audit->Flush().ok());
  json rows = client().Get("/v1/audit?action=assess&entity_id=r1", token("auditor")).json()["rows"];
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["actor"], "r1");
  EXPECT_EQ(rows[0]["details"]["outputs"]["action"], "ask_human");
  // A summary of the frame, never the frame itself.
  EXPECT_FALSE(rows[0]["details"]["inputs"]["embedding"].contains("values"));
  EXPECT_EQ(rows[0]["details"]["inputs"]["embedding"]["dims"], 2);
}

TEST_F(AuditApiTest, BadQueryParametersNameTheField) {
  for (const auto& [query, field] :
       std::vector<std::pair<std::string, std::string>>{{"since=yesterday", "since"},
                                                        {"until=2026-13-45", "until"},
                                                        {"limit=0", "limit"},
                                                        {"limit=1001", "limit"},
                                                        {"after_seq=-1", "after_seq"},
                                                        {"format=xml", "format"}}) {
    HttpResult r = client().Get("/v1/audit?" + query, token("auditor"));
    EXPECT_EQ(r.status, 400) << query;
    EXPECT_EQ(r.header("content-type"), "application/problem+json") << query;
    EXPECT_EQ(r.json()["type"], "/problems/invalid-input") << query;
    EXPECT_EQ(r.json()["field"], field) << query;
  }
  EXPECT_EQ(client().Get("/v1/audit?limit=1000", token("auditor")).status, 200);
}

TEST_F(AuditApiTest, NdjsonStreamsEveryMatchingRowAsAnAttachment) {
  AppendRows(1234);  // more than one of the server's pages
  const int64_t total = TotalRows();
  HttpResult r = client().Get("/v1/audit?format=ndjson", token("auditor"));
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.header("content-type"), "application/x-ndjson");
  EXPECT_NE(r.header("content-disposition").find("attachment"), std::string::npos);
  EXPECT_EQ(r.header("transfer-encoding"), "chunked");
  std::vector<std::string> lines = Lines(r.body);
  ASSERT_EQ(static_cast<int64_t>(lines.size()), total);
  for (size_t i = 0; i < lines.size(); ++i) {
    json row = json::parse(lines[i]);
    ASSERT_EQ(row["seq"], static_cast<int64_t>(i) + 1);
  }
  HttpResult bulk =
      client().Get("/v1/audit?format=ndjson&entity_id=bulk&after_seq=100", token("auditor"));
  EXPECT_EQ(Lines(bulk.body).size(), 1234u - (100 - 4));
}

TEST_F(AuditApiTest, CsvStreamsAHeaderThenOneLinePerRow) {
  AppendRows(600);
  HttpResult r = client().Get("/v1/audit?format=csv&entity_id=bulk", token("auditor"));
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.header("content-type").rfind("text/csv", 0), 0u);
  EXPECT_NE(r.header("content-disposition").find("kenning-audit.csv"), std::string::npos);
  std::vector<std::string> lines = Lines(r.body);
  ASSERT_EQ(lines.size(), 601u);
  EXPECT_EQ(lines[0].rfind("seq,time,actor", 0), 0u);
  EXPECT_EQ(lines[1].rfind("5,", 0), 0u);
}

TEST_F(AuditApiTest, VerifyReportsAnIntactChain) {
  AppendRows(3);
  HttpResult r = client().Get("/v1/audit/verify", token("auditor"));
  ASSERT_EQ(r.status, 200);
  json v = r.json();
  EXPECT_EQ(v["ok"], true);
  EXPECT_EQ(v["rows"], 7);
  EXPECT_TRUE(v["first_bad"].is_null());
  EXPECT_TRUE(v["message"].is_string());
}

TEST_F(AuditApiTest, OnlyAuditorsAndAdminsReadTheAudit) {
  EXPECT_EQ(client().Get("/v1/audit", token("admin")).status, 200);
  EXPECT_EQ(client().Get("/v1/audit/verify", token("admin")).status, 200);
  EXPECT_EQ(client().Get("/v1/audit", token("expert")).status, 403);
  EXPECT_EQ(client().Get("/v1/audit?format=csv", token("robot")).status, 403);
  EXPECT_EQ(client().Get("/v1/audit/verify").status, 401);
}

TEST_F(AuditApiTest, CreatedTokenWorksAndIsShownOnce) {
  HttpResult r = client().Post("/v1/tokens",
                               {{"name", "bob"}, {"role", "expert"}, {"expires_at", "2999-01-01"}},
                               token("admin"));
  ASSERT_EQ(r.status, 201) << r.body;
  json t = r.json();
  EXPECT_EQ(t["name"], "bob");
  EXPECT_EQ(t["role"], "expert");
  EXPECT_EQ(t["expires_at"], "2999-01-01T00:00:00.000Z");
  EXPECT_GT(t["id"].get<int64_t>(), 0);
  const std::string text = t["token"];
  EXPECT_EQ(text.rfind("kn_", 0), 0u);
  EXPECT_GE(text.size(), 3u + 43u);  // 256 bits in base64url
  json me = client().Get("/v1/whoami", text).json();
  EXPECT_EQ(me["name"], "bob");
  EXPECT_EQ(me["role"], "expert");

  HttpResult list = client().Get("/v1/tokens", token("admin"));
  ASSERT_EQ(list.status, 200);
  EXPECT_EQ(list.json()["tokens"].size(), 5u);
  EXPECT_EQ(list.body.find(text), std::string::npos);
  EXPECT_EQ(list.body.find(ontology::HashTokenText(text)), std::string::npos);
  const json tokens = list.json()["tokens"];  // owned: json() returns a temporary
  for (const json& row : tokens) {
    EXPECT_FALSE(row.contains("token"));
    EXPECT_TRUE(row["revoked_at"].is_null());
  }
}

TEST_F(AuditApiTest, RevokedTokenFailsAtOnce) {
  json t = client().Post("/v1/tokens", {{"name", "r9"}, {"role", "robot"}}, token("admin")).json();
  const std::string text = t["token"];
  ASSERT_EQ(client().Get("/v1/whoami", text).status, 200);  // now cached
  HttpResult del =
      client().Delete("/v1/tokens/" + std::to_string(t["id"].get<int64_t>()), token("admin"));
  ASSERT_EQ(del.status, 200) << del.body;
  EXPECT_TRUE(del.json()["revoked_at"].is_string());
  HttpResult after = client().Get("/v1/whoami", text);
  EXPECT_EQ(after.status, 401);
  EXPECT_EQ(after.json()["type"], "/problems/unauthenticated");
  EXPECT_EQ(after.header("www-authenticate"), "Bearer realm=\"kenning\"");
  json revoke = client().Get("/v1/audit?action=token.revoke", token("auditor")).json();
  ASSERT_EQ(revoke["rows"].size(), 1u);
  EXPECT_EQ(revoke["rows"][0]["actor"], "root");
  // Revoking again changes nothing; an unknown id is not found.
  EXPECT_EQ(client()
                .Delete("/v1/tokens/" + std::to_string(t["id"].get<int64_t>()), token("admin"))
                .status,
            200);
  EXPECT_EQ(client().Delete("/v1/tokens/999", token("admin")).status, 404);
  EXPECT_EQ(client().Delete("/v1/tokens/abc", token("admin")).status, 404);
}

TEST_F(AuditApiTest, TokenRequestsAreValidated) {
  for (const auto& [body, field] : std::vector<std::pair<json, std::string>>{
           {{{"role", "robot"}}, "name"},
           {{{"name", ""}, {"role", "robot"}}, "name"},
           {{{"name", std::string(129, 'x')}, {"role", "robot"}}, "name"},
           {{{"name", "a\nb"}, {"role", "robot"}}, "name"},
           {{{"name", "x"}}, "role"},
           {{{"name", "x"}, {"role", "superuser"}}, "role"},
           {{{"name", "x"}, {"role", 3}}, "role"},
           {{{"name", "x"}, {"role", "robot"}, {"expires_at", "soon"}}, "expires_at"},
           {{{"name", "x"}, {"role", "robot"}, {"expires_at", "2001-01-01"}}, "expires_at"}}) {
    HttpResult r = client().Post("/v1/tokens", body, token("admin"));
    EXPECT_EQ(r.status, 400) << body.dump();
    EXPECT_EQ(r.json()["type"], "/problems/invalid-input") << body.dump();
    EXPECT_EQ(r.json()["field"], field) << body.dump();
  }
  EXPECT_EQ(client().Get("/v1/tokens", token("auditor")).status, 403);
  EXPECT_EQ(client().Post("/v1/tokens", {{"name", "x"}, {"role", "admin"}}, token("expert")).status,
            403);
  EXPECT_EQ(client().Get("/v1/tokens", token("admin")).json()["tokens"].size(), 4u);
}

}  // namespace
}  // namespace kenning::testing
