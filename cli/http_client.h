#ifndef KENNING_CLI_HTTP_CLIENT_H_
#define KENNING_CLI_HTTP_CLIENT_H_

#include <string>
#include <vector>

#include "base/status_or.h"

namespace kenning::cli {

struct HttpResponse {
  long status = 0;  //!< the HTTP status code
  std::string body;
};

//! A small blocking HTTP/1.1 client over libcurl for commands that talk to a
//! running kenning (`kenning demo`). One request at a time per call; safe to
//! use from several threads (each call has its own curl handle).
class HttpClient {
 public:
  //! `base_url` like "http://127.0.0.1:8080" (no trailing slash needed).
  explicit HttpClient(std::string base_url);

  //! Any HTTP status is a response; Unavailable when the server cannot be
  //! reached or the request timed out (the message names the URL).
  StatusOr<HttpResponse> Request(const std::string& method, const std::string& path,
                                 const std::string& body, const std::string& content_type,
                                 const std::string& token, long timeout_ms = 30000) const;

  //! Percent-encodes a query-parameter value.
  static std::string Escape(const std::string& value);

  const std::string& base_url() const { return base_; }

 private:
  std::string base_;
};

//! A refused request as a Status naming `what`, the HTTP status and the
//! problem's detail (or the start of the body): Unauthenticated for 401,
//! PermissionDenied for 403, NotFound for 404, InvalidArgument for 400 and
//! 422, Unavailable otherwise.
Status HttpError(const std::string& what, const HttpResponse& r);

}  // namespace kenning::cli

#endif  // KENNING_CLI_HTTP_CLIENT_H_
