#include "tests/server/server_fixture.h"
#include "tests/reasoning/toy_world.h"

#include <fstream>

namespace kenning::testing {

namespace fs = std::filesystem;

void ServerTest::SetUp() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  dir_ = fs::temp_directory_path() / ("kenning-server-" + std::string(info->test_suite_name()) +
                                      "-" + info->name() + "-" + std::to_string(getpid()));
  fs::remove_all(dir_);
  fs::create_directories(dir_);
  vectors_ = testing::ToyWords(dir_, "nature 0.9 0 0.1\nwoods 0.95 0.05 0\nlab 0.1 0.9 0.2\n");
  ASSERT_NE(vectors_, nullptr);
  semantic_ = std::make_unique<reasoning::SemanticSpace>(*vectors_);
  auto store = ontology::SqliteStore::OpenDataDir(dir_ / "data");
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  store_ = *std::move(store);
  for (const auto& [role, name] : std::map<std::string, std::string>{
           {"robot", "r1"}, {"expert", "alice"}, {"auditor", "audrey"}, {"admin", "root"}}) {
    auto parsed = ontology::ParseRole(role);
    ASSERT_TRUE(parsed.ok());
    auto t = store_->CreateToken(name, *parsed, "", ontology::LocalOperator());
    ASSERT_TRUE(t.ok()) << t.status().ToString();
    tokens_[role] = t->plaintext;
  }
  method_ = reasoning::DefaultMethod();
  method_.features = reasoning::VisualFeatures::kRaw;
  StartServer();
}

void ServerTest::StartServer(server::ApiLimits limits, server::HttpLimits http) {
  StopServer();
  reasoning::ServiceOptions options = testing::ToyServiceOptions(method_, semantic_.get());
  options.audit_assessments = false;
  auto service = reasoning::CompetenceService::Create(*store_, std::move(options));
  ASSERT_TRUE(service.ok()) << service.status().ToString();
  service_ = *std::move(service);
  server::ApiDeps deps;
  deps.store = store_.get();
  deps.service = service_.get();
  deps.embedder = embedder_;
  deps.embedder_name = "toy-2d";
  deps.vectors_info = "toy words";
  deps.web_dir = std::string(KENNING_SOURCE_DIR) + "/web";
  deps.openapi_path = std::string(KENNING_SOURCE_DIR) + "/docs/openapi.yaml";
  http.threads = 16;
  deps.limits = limits;
  if (deps.limits.max_waits == 0) deps.limits.max_waits = server::DefaultMaxWaits(http.threads);
  api_ = std::make_unique<server::Api>(std::move(deps));
  server::Api* api = api_.get();
  http_ = std::make_unique<server::HttpServer>(http, [this, api](const server::HttpRequest& r) {
    {
      std::lock_guard<std::mutex> lock(received_mu_);
      ++received_[r.method + " " + r.path];
    }
    return api->Handle(r);
  });
  auto port = http_->Bind("127.0.0.1", 0);
  ASSERT_TRUE(port.ok()) << port.status().ToString();
  port_ = *port;
  serving_ = std::thread([this] { (void)http_->Run(); });
  while (!http_->running()) std::this_thread::yield();
  client_ = std::make_unique<HttpClient>(port_);
}

void ServerTest::StopServer() {
  if (api_) api_->Shutdown();
  if (http_) http_->Stop();
  if (serving_.joinable()) serving_.join();
  http_.reset();
  api_.reset();
  service_.reset();
}

void ServerTest::TearDown() {
  StopServer();
  store_.reset();
  fs::remove_all(dir_);
}

size_t ServerTest::Received(const std::string& method, const std::string& path) const {
  std::lock_guard<std::mutex> lock(received_mu_);
  auto it = received_.find(method + " " + path);
  return it == received_.end() ? 0 : it->second;
}

std::vector<ontology::AuditRecord> ServerTest::AuditRows(const std::string& action) {
  ontology::AuditFilter filter;
  filter.action = action;
  std::vector<ontology::AuditRecord> rows;
  EXPECT_TRUE(store_
                  ->QueryAudit(filter,
                               [&](const ontology::AuditRecord& r) {
                                 rows.push_back(r);
                                 return true;
                               })
                  .ok());
  return rows;
}

HttpResult ServerTest::AssessAt(float x, float y, const std::string& session) {
  return client_->Post("/v1/assess", {{"robot", "r1"}, {"session", session}, {"embedding", {x, y}}},
                       token("robot"));
}

}  // namespace kenning::testing
