#ifndef KENNING_SERVER_HTTP_SERVER_H_
#define KENNING_SERVER_HTTP_SERVER_H_

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "server/http.h"

namespace kenning::server {

//! Every limit the HTTP library offers, with kenning's defaults.
struct HttpLimits {
  size_t max_body_bytes = 16u << 20;  //!< larger bodies get 413 before they are read
  int read_timeout_s = 5;             //!< per read of a request (slow clients)
  int write_timeout_s = 5;
  int keep_alive_timeout_s = 5;
  size_t keep_alive_max_requests = 10000;  //!< per connection, then it is closed
  //! Most connection threads (one per open connection, started as needed
  //! and let go after 30 s idle); past it new connections wait.
  size_t threads = 4096;
  int listen_backlog = 1024;
  size_t max_headers = 100;  //!< header fields per request; more get 431
  //! Addresses of reverse proxies (nginx, docs/deploy/) whose X-Forwarded-For
  //! names the client: for requests from them the client address (rate limits,
  //! audit) is the address the proxy appended last. Empty: trust no header.
  std::vector<std::string> trusted_proxies;
};

//! The whole application as the HTTP layer sees it: one function from
//! request to response. Must be thread-safe.
using HttpHandler = std::function<HttpResponse(const HttpRequest&)>;

//! A threaded HTTP/1.1 server (cpp-httplib, hidden behind this class: the
//! only file in kenning that includes httplib.h). TCP_NODELAY is set on the
//! listening socket, which accepted sockets inherit on Linux.
class HttpServer {
 public:
  HttpServer(HttpLimits limits, HttpHandler handler);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  //! Binds `host:port` (port 0: a free one). Returns the bound port;
  //! Unavailable when the address is taken or cannot be bound.
  StatusOr<int> Bind(const std::string& host, int port);
  //! Serves until Stop; blocks. Call after Bind.
  Status Run();
  //! Stops accepting, lets in-flight requests finish, returns at once; Run
  //! then returns. Safe from any thread (not from a signal handler).
  void Stop();
  bool running() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_HTTP_SERVER_H_
