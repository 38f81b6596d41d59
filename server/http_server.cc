#include "server/http_server.h"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <optional>

#include <nlohmann/json.hpp>

#include "base/elastic_pool.h"
#include "httplib.h"

namespace kenning::server {
namespace {

// The library's task queue on an ElasticPool: a connection thread is
// started when every thread is busy and let go after 30 s idle, so the bound
// can be high (a fleet's long-polls) while an idle server keeps few threads.
class PoolQueue : public httplib::TaskQueue {
 public:
  explicit PoolQueue(size_t max_threads)
      : pool_({.min_threads = std::min<size_t>(8, max_threads), .max_threads = max_threads}) {}
  void enqueue(std::function<void()> fn) override { pool_.Enqueue(std::move(fn)); }
  void shutdown() override { pool_.Shutdown(); }

 private:
  ElasticPool pool_;
};

// Adapts the library's sink to kenning's StreamSink.
class SinkAdapter : public StreamSink {
 public:
  explicit SinkAdapter(httplib::DataSink& sink) : sink_(sink) {}
  bool Write(std::string_view data) override {
    if (!sink_.is_writable()) return false;
    return sink_.write(data.data(), data.size());
  }
  // The library's writability check also peeks at the socket: a client that
  // closed its end reads as end of stream.
  bool Alive() override { return sink_.is_writable(); }

 private:
  httplib::DataSink& sink_;
};

// The client's address: the connection's peer, or for a trusted proxy the
// last address it appended to X-Forwarded-For (earlier entries come from the
// client and prove nothing).
std::string ClientAddress(const httplib::Request& in, const std::vector<std::string>& proxies) {
  if (std::find(proxies.begin(), proxies.end(), in.remote_addr) == proxies.end()) {
    return in.remote_addr;
  }
  std::string forwarded = in.get_header_value("X-Forwarded-For");
  size_t comma = forwarded.rfind(',');
  std::string last = comma == std::string::npos ? forwarded : forwarded.substr(comma + 1);
  const size_t b = last.find_first_not_of(" \t");
  const size_t e = last.find_last_not_of(" \t");
  return b == std::string::npos ? in.remote_addr : last.substr(b, e - b + 1);
}

// What the HTTP layer must refuse before it reads a body. cpp-httplib 0.11.4
// reads no body for GET, HEAD and OPTIONS, so one sent anyway would be parsed
// as the next request on the connection (request smuggling behind a proxy
// that shares its upstream connections); it reads a POST, PUT, PATCH or
// DELETE without Content-Length to the end of the stream (POST, PUT and PATCH
// are refused, a DELETE is answered without a body), inflates a
// compressed body without bound and reads a chunked one past the payload
// limit. Every refusal closes the connection: its unread bytes must not be
// taken for another request.
struct Refusal {
  int status = 0;
  std::string type, title, detail;
};

bool TakesNoBody(const std::string& method) {
  return method == "GET" || method == "HEAD" || method == "OPTIONS" || method == "TRACE";
}

std::optional<Refusal> RefuseFraming(const httplib::Request& req) {
  const size_t lengths = req.get_header_value_count("Content-Length");
  const std::string length = req.get_header_value("Content-Length");
  if (lengths > 1 ||
      (lengths == 1 && (length.empty() || length.size() > 19 ||
                        length.find_first_not_of("0123456789") != std::string::npos))) {
    return Refusal{400, "bad-request", "Bad Request",
                   "The request needs exactly one Content-Length header holding a decimal "
                   "number of bytes; this one has " +
                       std::to_string(lengths) + (lengths == 1 ? " ('" + length + "')" : "") + "."};
  }
  const bool chunked = req.has_header("Transfer-Encoding");
  const bool has_body =
      chunked || (lengths == 1 && length.find_first_not_of('0') != std::string::npos);
  if (TakesNoBody(req.method) && has_body) {
    return Refusal{400, "bad-request", "Bad Request",
                   req.method + " requests carry no body, and this one declares one (" +
                       (chunked ? "Transfer-Encoding" : "Content-Length: " + length) +
                       "); send it without a body. The connection is closed."};
  }
  if (chunked) {
    return Refusal{411, "length-required", "Length Required",
                   "Chunked request bodies are not accepted; send the body with a "
                   "Content-Length header."};
  }
  // A DELETE without either has no body (RFC 9112 section 6.3), as curl and
  // browsers send it: the pre-routing handler answers it without reading.
  if (!TakesNoBody(req.method) && req.method != "DELETE" && lengths == 0) {
    return Refusal{411, "length-required", "Length Required",
                   req.method +
                       " needs a Content-Length header, also without a body "
                       "('Content-Length: 0'; with curl: -H 'Content-Length: 0')."};
  }
  return std::nullopt;
}

std::optional<Refusal> RefuseEarly(const httplib::Request& req, const HttpLimits& limits) {
  if (auto framing = RefuseFraming(req)) return framing;
  // The library files the connection's addresses among the headers.
  size_t fields = req.headers.size();
  for (const char* own : {"REMOTE_ADDR", "REMOTE_PORT", "LOCAL_ADDR", "LOCAL_PORT"}) {
    if (req.has_header(own) && fields > 0) --fields;
  }
  if (fields > limits.max_headers) {
    return Refusal{431, "too-large", "Request Header Fields Too Large",
                   "The request has " + std::to_string(fields) + " header fields; the limit is " +
                       std::to_string(limits.max_headers) + "."};
  }
  std::string encoding = req.get_header_value("Content-Encoding");
  if (!encoding.empty() && encoding != "identity") {
    return Refusal{
        415, "unsupported-media-type", "Unsupported Media Type",
        "Content-Encoding '" + encoding + "' is not accepted; send the body uncompressed."};
  }
  return std::nullopt;
}

// Answers `body` and closes the connection after it. The library closes a
// connection whose response provider reports failure, after writing what the
// provider wrote; 0.11.4 offers a handler no other way to close one. A HEAD
// request is answered as a GET here (the library writes no body for HEAD, so
// the provider would never run): only a refused HEAD gets there, and its
// connection ends with this response.
void AnswerAndClose(const httplib::Request& req, httplib::Response& res, std::string body,
                    const std::string& content_type) {
  if (req.method == "HEAD") const_cast<httplib::Request&>(req).method = "GET";
  res.set_header("Connection", "close");
  auto text = std::make_shared<std::string>(std::move(body));
  res.set_content_provider(
      text->size(), content_type, [text](size_t offset, size_t length, httplib::DataSink& sink) {
        if (offset < text->size()) {
          sink.write(text->data() + offset, std::min(length, text->size() - offset));
        }
        return false;
      });
}

HttpRequest ToRequest(const httplib::Request& in, const HttpLimits& limits) {
  HttpRequest r;
  r.method = in.method;
  r.path = in.path;
  for (const auto& [k, v] : in.params) r.query.emplace(k, v);
  for (const auto& [k, v] : in.headers) r.headers.emplace(k, v);
  r.body = in.body;
  for (const auto& [name, part] : in.files) {
    r.form.push_back({part.name, part.filename, part.content_type, part.content});
  }
  r.remote_addr = ClientAddress(in, limits.trusted_proxies);
  return r;
}

void FromResponse(HttpResponse out, httplib::Response& res) {
  res.status = out.status;
  for (const auto& [k, v] : out.headers) res.set_header(k, v);
  if (out.stream) {
    auto producer = std::make_shared<StreamProducer>(std::move(out.stream));
    res.set_chunked_content_provider(out.content_type, [producer](size_t, httplib::DataSink& sink) {
      SinkAdapter adapter(sink);
      if (*producer) (*producer)(adapter);
      // What the stream holds (a wait's lease, a watch ticket) ends before the
      // answer does, so a client that has read it may open its next wait at once.
      *producer = nullptr;
      sink.done();
      return true;
    });
  } else {
    res.set_content(std::move(out.body), out.content_type.c_str());
  }
}

// The library answers some requests itself (413 over the payload limit, 400
// for a malformed request line): give those a problem+json body too.
// 413 carries the same stable type as the API's own size limits.
std::string LibraryProblem(int status, size_t max_body_bytes) {
  std::string title = status == 413   ? "Content Too Large"
                      : status == 414 ? "URI Too Long"
                      : status == 404 ? "Not Found"
                                      : "Bad Request";
  std::string type = status == 413 ? "too-large" : "bad-request";
  std::string detail =
      status == 413
          ? "The request body is over the limit of " + std::to_string(max_body_bytes) +
                " bytes; send a smaller body."
          : "The HTTP layer refused the request (" + title + "); check its size and framing.";
  return "{\"type\":\"/problems/" + type + "\",\"title\":\"" + title +
         "\",\"status\":" + std::to_string(status) + ",\"detail\":\"" + detail + "\"}";
}

}  // namespace

struct HttpServer::Impl {
  HttpLimits limits;
  HttpHandler handler;
  httplib::Server server;
  std::atomic<int> listen_fd{-1};
};

HttpServer::HttpServer(HttpLimits limits, HttpHandler handler) : impl_(std::make_unique<Impl>()) {
  impl_->limits = limits;
  impl_->handler = std::move(handler);
  httplib::Server& s = impl_->server;
  s.set_payload_max_length(limits.max_body_bytes);
  s.set_read_timeout(limits.read_timeout_s, 0);
  s.set_write_timeout(limits.write_timeout_s, 0);
  s.set_keep_alive_timeout(limits.keep_alive_timeout_s);
  s.set_keep_alive_max_count(limits.keep_alive_max_requests);
  s.set_tcp_nodelay(true);
  const size_t threads = limits.threads;
  s.new_task_queue = [threads] { return new PoolQueue(threads); };
  Impl* impl = impl_.get();
  s.set_socket_options([impl](socket_t fd) {
    int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof(yes));
    impl->listen_fd = fd;
  });
  auto route = [impl](const httplib::Request& req, httplib::Response& res) {
    FromResponse(impl->handler(ToRequest(req, impl->limits)), res);
  };
  for (const char* pattern : {"/.*", "\\*"}) {
    s.Get(pattern, route);
    s.Post(pattern, route);
    s.Put(pattern, route);
    s.Patch(pattern, route);
    s.Delete(pattern, route);
    s.Options(pattern, route);
  }
  s.set_pre_routing_handler([impl](const httplib::Request& req, httplib::Response& res) {
    auto refusal = RefuseEarly(req, impl->limits);
    if (!refusal) {
      // The library would read a body-less DELETE to the end of the stream.
      if (req.method != "DELETE" || req.has_header("Content-Length")) {
        return httplib::Server::HandlerResponse::Unhandled;
      }
      FromResponse(impl->handler(ToRequest(req, impl->limits)), res);
      return httplib::Server::HandlerResponse::Handled;
    }
    res.status = refusal->status;
    nlohmann::json problem = {{"type", "/problems/" + refusal->type},
                              {"title", refusal->title},
                              {"status", refusal->status},
                              {"detail", refusal->detail}};
    AnswerAndClose(req, res, problem.dump(), "application/problem+json");
    return httplib::Server::HandlerResponse::Handled;
  });
  s.set_error_handler(httplib::Server::HandlerWithResponse(
      [max_body = limits.max_body_bytes](const httplib::Request&, httplib::Response& res) {
        if (!res.body.empty() || res.content_provider_) {
          return httplib::Server::HandlerResponse::Unhandled;
        }
        res.set_content(LibraryProblem(res.status, max_body), "application/problem+json");
        return httplib::Server::HandlerResponse::Handled;
      }));
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    res.status = 500;
    res.set_content(
        "{\"type\":\"/problems/internal\",\"title\":\"Internal Server "
        "Error\",\"status\":500,\"detail\":\"An unexpected error ended the request; it is "
        "logged. Retry, and report it if it persists.\"}",
        "application/problem+json");
  });
}

HttpServer::~HttpServer() { Stop(); }

StatusOr<int> HttpServer::Bind(const std::string& host, int port) {
  int bound = port == 0 ? impl_->server.bind_to_any_port(host)
                        : (impl_->server.bind_to_port(host, port) ? port : -1);
  if (bound < 0) {
    return UnavailableError("cannot listen on " + host + ":" + std::to_string(port) +
                            " (address in use or not available); choose another --listen");
  }
  // The library listens with a small fixed backlog; listen() again raises it.
  if (impl_->listen_fd >= 0) ::listen(impl_->listen_fd, impl_->limits.listen_backlog);
  return bound;
}

Status HttpServer::Run() {
  if (!impl_->server.listen_after_bind()) {
    return UnavailableError("the HTTP server stopped unexpectedly");
  }
  return Status::Ok();
}

void HttpServer::Stop() {
  if (impl_->server.is_running()) impl_->server.stop();
}

bool HttpServer::running() const { return impl_->server.is_running(); }

}  // namespace kenning::server
