#ifndef KENNING_SERVER_HOST_H_
#define KENNING_SERVER_HOST_H_

#include <cstdio>
#include <memory>
#include <string>

#include "base/status_or.h"
#include "server/api.h"
#include "server/fleet_sync.h"
#include "server/http_server.h"

namespace kenning::server {

//! Everything `kenning serve` needs to start, each also a flag, a config-file
//! key and an environment variable (cli/serve_command.cc).
struct HostOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  //!< 0: any free port
  std::string data_dir = "var";
  //! postgresql://...: the store is this PostgreSQL database, not data_dir's.
  std::string store_uri;
  std::string vectors = "var/vectors/wink-100d.kvec";
  std::string embedder = "mobilenetv2";  //!< "mobilenetv2", "gist" or an ONNX config file
  //! An image folder (one subfolder per environment) or a reference file;
  //! empty: the set already in the store, else the shared scene15 train split.
  std::string references;
  std::string method = "default";
  std::string web_dir;       //!< empty: no page
  std::string openapi_path;  //!< empty: /v1/openapi.yaml answers 404
  HttpLimits http;
  ApiLimits api;
  size_t max_sessions = 4096;      //!< see ServiceOptions::max_sessions
  bool create_admin_token = true;  //!< on first start with no tokens
  std::FILE* log = stderr;         //!< progress and the start banner
};

//! A running kenning: store, vectors, embedder, calibrated references, the
//! competence service, the API and the HTTP server, owned together and torn
//! down in the right order.
class Host {
 public:
  //! Opens and checks everything and binds the port; nothing is served yet.
  //! Errors name the file or flag to fix; the store is not modified before
  //! the vectors, embedder and references all opened.
  static StatusOr<std::unique_ptr<Host>> Start(const HostOptions& options);
  ~Host();

  //! Serves until Stop (blocks).
  Status Run();
  //! Graceful: stops accepting, wakes streams, finishes in-flight requests.
  void Stop();

  int port() const { return port_; }
  //! The admin token created on first start (empty otherwise); shown once.
  const std::string& first_admin_token() const { return admin_token_; }
  Api& api() { return *api_; }
  ontology::Store& store();

 private:
  struct Parts;
  Host();
  std::unique_ptr<Parts> parts_;
  std::unique_ptr<Api> api_;
  std::unique_ptr<FleetSync> fleet_;  // follows other writers of the store
  std::unique_ptr<HttpServer> http_;
  int port_ = 0;
  std::string admin_token_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_HOST_H_
