#ifndef KENNING_SERVER_HTTP_H_
#define KENNING_SERVER_HTTP_H_

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kenning::server {

//! Header names compare case-insensitively (RFC 9110 §5.1).
struct HeaderLess {
  bool operator()(std::string_view a, std::string_view b) const;
};
using Headers = std::map<std::string, std::string, HeaderLess>;

//! One part of a multipart/form-data body.
struct FormPart {
  std::string name;
  std::string filename;
  std::string content_type;
  std::string content;
};

//! A request as kenning's handlers see it; independent of the HTTP library.
struct HttpRequest {
  std::string method;  //!< "GET", "POST", ...
  std::string path;    //!< without the query string, percent-decoded
  std::multimap<std::string, std::string> query;
  Headers headers;
  std::string body;
  std::vector<FormPart> form;  //!< multipart/form-data parts, when the body was one
  std::string remote_addr;

  //! The first query value of `key`, or nullopt.
  std::optional<std::string> Query(const std::string& key) const;
  //! The header's value, or "" when absent.
  std::string Header(const std::string& name) const;
};

//! Writes a streamed body in pieces. Write returns false once the client is
//! gone; the producer must then return.
class StreamSink {
 public:
  virtual ~StreamSink() = default;
  virtual bool Write(std::string_view data) = 0;
  //! False once the client has closed its end (checked without writing), so a
  //! producer that waits between writes can end when its client leaves.
  virtual bool Alive() = 0;
};

//! A stream producer: runs on the connection's thread until it returns.
using StreamProducer = std::function<void(StreamSink&)>;

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  Headers headers;
  StreamProducer stream;  //!< when set, `body` is ignored and the answer is chunked

  static HttpResponse Json(int status, std::string body);
  static HttpResponse Text(int status, std::string content_type, std::string body);
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_HTTP_H_
