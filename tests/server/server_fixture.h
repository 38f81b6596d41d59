#ifndef KENNING_TESTS_SERVER_SERVER_FIXTURE_H_
#define KENNING_TESTS_SERVER_SERVER_FIXTURE_H_

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "ontology/sqlite_store.h"
#include "reasoning/competence_service.h"
#include "reasoning/semantic_space.h"
#include "server/api.h"
#include "server/http_server.h"
#include "tests/server/http_client.h"
#include "wordvec/word_vectors.h"

namespace kenning::testing {

//! A real kenning API on a free port over a temporary SQLite store, in a toy
//! world worked out on paper: three reference environments on a plane —
//! office around (0, 0), kitchen around (0, 6), forest around (6, 0) — and a
//! word space where forest lies near "nature". Frames are 2-D embeddings.
//! One token per role: token("robot") is named "r1".
class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  //! Starts (or restarts, keeping the store) the server.
  void StartServer(server::ApiLimits limits = {}, server::HttpLimits http = {});
  void StopServer();

  const std::string& token(const std::string& role) { return tokens_[role]; }
  HttpClient& client() { return *client_; }
  //! POST /v1/assess of the point (x, y) for robot r1 with the robot token.
  HttpResult AssessAt(float x, float y, const std::string& session = "drive-1");
  //! How many requests `method path` (path without the query) have reached
  //! the API so far, so a test can act once one is being served.
  size_t Received(const std::string& method, const std::string& path) const;
  //! The audit rows whose action is `action`, oldest first, read from the store.
  std::vector<ontology::AuditRecord> AuditRows(const std::string& action);

  std::filesystem::path dir_;
  //! The method the next StartServer serves: the default, on raw features
  //! (points on a plane, not directions).
  reasoning::MethodConfig method_;
  std::unique_ptr<wordvec::WordVectors> vectors_;
  std::unique_ptr<reasoning::SemanticSpace> semantic_;
  std::unique_ptr<ontology::SqliteStore> store_;
  std::unique_ptr<reasoning::CompetenceService> service_;
  //! Image input for the next StartServer (not owned; null: images answer 503).
  vision::VisualEmbedder* embedder_ = nullptr;
  std::unique_ptr<server::Api> api_;
  std::unique_ptr<server::HttpServer> http_;
  std::thread serving_;
  std::unique_ptr<HttpClient> client_;
  std::map<std::string, std::string> tokens_;
  int port_ = 0;
  mutable std::mutex received_mu_;
  std::map<std::string, size_t> received_;  // "METHOD path" -> count
};

//! The value of an unlabelled Prometheus sample in /metrics text, -1 when
//! absent.
inline double MetricValue(const std::string& text, const std::string& name) {
  const size_t at = text.find("\n" + name + " ");
  return at == std::string::npos ? -1 : std::stod(text.substr(at + name.size() + 2));
}

}  // namespace kenning::testing

#endif  // KENNING_TESTS_SERVER_SERVER_FIXTURE_H_
