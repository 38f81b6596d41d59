// docs/openapi.yaml and the routes the server registers agree: the same
// (method, path) pairs, with the same roles.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using RoleTable = std::map<std::string, std::set<std::string>>;  // "GET /v1/x" → roles

std::string Trim(std::string s) {
  const size_t b = s.find_first_not_of(" \t\r");
  const size_t e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::string Unquote(std::string s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

size_t Indent(const std::string& line) { return line.find_first_not_of(' '); }

// The `paths:` section of the document as the layout it promises: path keys
// at two spaces, method keys at four, `x-roles: [a, b]` at six. Not a YAML
// parser; enough for a document written to that layout, and loud otherwise.
RoleTable ReadPaths(std::istream& in) {
  static const std::set<std::string> kMethods = {"get", "put", "post", "delete", "patch"};
  RoleTable table;
  std::string line, path, op;
  bool in_paths = false;
  while (std::getline(in, line)) {
    if (Trim(line).empty() || Trim(line).front() == '#') continue;
    const size_t indent = Indent(line);
    if (indent == 0) {
      in_paths = Trim(line) == "paths:";
      continue;
    }
    if (!in_paths) continue;
    const std::string text = Trim(line);
    const size_t colon = text.find(':');
    const std::string key = colon == std::string::npos ? "" : Unquote(text.substr(0, colon));
    if (indent == 2) {
      path = key;
      op.clear();
    } else if (indent == 4 && kMethods.count(key)) {
      std::string m = key;
      for (char& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      op = m + " " + path;
      EXPECT_FALSE(table.count(op)) << op << " is described twice";
      table[op];
    } else if (indent == 6 && key == "x-roles" && !op.empty()) {
      std::string list = Trim(text.substr(colon + 1));
      EXPECT_TRUE(list.size() >= 2 && list.front() == '[' && list.back() == ']')
          << op << ": x-roles must be a flow list";
      std::stringstream items(list.substr(1, list.size() - 2));
      std::string item;
      while (std::getline(items, item, ',')) table[op].insert(Unquote(Trim(item)));
    }
  }
  return table;
}

std::set<std::string> RoleNames(unsigned bits) {
  std::set<std::string> out;
  if (bits & server::kPublic) out.insert("public");
  if (bits & server::kRobot) out.insert("robot");
  if (bits & server::kExpert) out.insert("expert");
  if (bits & server::kAuditor) out.insert("auditor");
  if (bits & server::kAdmin) out.insert("admin");
  return out;
}

std::string Join(const std::set<std::string>& s) {
  std::string out;
  for (const std::string& x : s) out += (out.empty() ? "" : ", ") + x;
  return "[" + out + "]";
}

RoleTable ReadDocument() {
  std::ifstream in(std::string(KENNING_SOURCE_DIR) + "/docs/openapi.yaml");
  EXPECT_TRUE(in) << "docs/openapi.yaml is missing";
  return ReadPaths(in);
}

TEST(OpenApiReaderTest, ReadsPathsMethodsAndRoles) {
  std::istringstream doc(
      "openapi: 3.1.0\n"
      "paths:\n"
      "  /v1/a/{id}:\n"
      "    get:\n"
      "      summary: x\n"
      "      x-roles: [robot, \"expert\"]\n"
      "      responses:\n"
      "        \"200\": {description: ok}\n"
      "    delete:\n"
      "      x-roles: [admin]\n"
      "  \"/healthz\":\n"
      "    get:\n"
      "      x-roles: [public]\n"
      "components:\n"
      "  get:\n"
      "    post:\n");
  RoleTable t = ReadPaths(doc);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t["GET /v1/a/{id}"], (std::set<std::string>{"robot", "expert"}));
  EXPECT_EQ(t["DELETE /v1/a/{id}"], (std::set<std::string>{"admin"}));
  EXPECT_EQ(t["GET /healthz"], (std::set<std::string>{"public"}));
}

TEST_F(ServerTest, OpenApiDescribesExactlyTheRegisteredRoutes) {
  const RoleTable doc = ReadDocument();
  ASSERT_FALSE(doc.empty());
  RoleTable server;
  for (const server::Route& r : api_->routes()) {
    const std::string op = r.method + " " + r.pattern;
    EXPECT_FALSE(server.count(op)) << op << " is registered twice";
    server[op] = RoleNames(r.roles);
  }
  std::set<std::string> undocumented, unserved;
  for (const auto& [op, roles] : server)
    if (!doc.count(op)) undocumented.insert(op);
  for (const auto& [op, roles] : doc)
    if (!server.count(op)) unserved.insert(op);
  EXPECT_TRUE(undocumented.empty())
      << "registered but not in docs/openapi.yaml: " << Join(undocumented);
  EXPECT_TRUE(unserved.empty()) << "in docs/openapi.yaml but not registered: " << Join(unserved);
  for (const auto& [op, roles] : server) {
    auto it = doc.find(op);
    if (it == doc.end()) continue;
    EXPECT_EQ(Join(it->second), Join(roles)) << op << ": x-roles disagree with the route table";
  }
}

TEST_F(ServerTest, OpenApiDocumentIsServedAndDeclaresBearerAuth) {
  HttpResult r = client().Get("/v1/openapi.yaml");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.header("content-type"), "application/yaml");
  EXPECT_EQ(r.body.rfind("openapi: 3.1", 0), 0u);
  EXPECT_NE(r.body.find("scheme: bearer"), std::string::npos);
  for (const char* schema : {"Assessment:", "Prompt:", "Statement:", "Concept:", "Relation:",
                             "Problem:", "TimelinePoint:", "AuditRow:"}) {
    EXPECT_NE(r.body.find(std::string("    ") + schema), std::string::npos) << schema;
  }
}

TEST_F(ServerTest, OpenApiListsEveryProblemTypeTheDocsName) {
  std::ifstream in(std::string(KENNING_SOURCE_DIR) + "/docs/openapi.yaml");
  std::stringstream s;
  s << in.rdbuf();
  for (const char* slug :
       {"invalid-input", "malformed-json", "unauthenticated", "forbidden", "not-found",
        "method-not-allowed", "conflict", "stale-version", "precondition-required", "too-large",
        "unsupported-media-type", "unparseable-statement", "cycle", "too-many-requests",
        "unavailable", "internal"}) {
    EXPECT_NE(s.str().find(std::string("/problems/") + slug), std::string::npos) << slug;
  }
}

}  // namespace
}  // namespace kenning::testing
