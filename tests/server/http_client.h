#ifndef KENNING_TESTS_SERVER_HTTP_CLIENT_H_
#define KENNING_TESTS_SERVER_HTTP_CLIENT_H_

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace kenning::testing {

struct HttpResult {
  long status = 0;
  std::map<std::string, std::string> headers;  //!< names lower-cased
  std::string body;
  nlohmann::json json() const;  //!< the body parsed (null when it is not JSON)
  std::string header(const std::string& lower_name) const;
};

//! A small blocking HTTP/1.1 client over libcurl, for driving a real kenning
//! server in tests (a separate, independent implementation of HTTP).
class HttpClient {
 public:
  explicit HttpClient(int port) : base_("http://127.0.0.1:" + std::to_string(port)) {}

  HttpResult Request(const std::string& method, const std::string& path,
                     const std::string& body = "", const std::vector<std::string>& headers = {},
                     long timeout_ms = 30000) const;

  //! Convenience: JSON body, Bearer token (when non-empty).
  HttpResult Get(const std::string& path, const std::string& token = "") const;
  HttpResult Post(const std::string& path, const nlohmann::json& body,
                  const std::string& token = "") const;
  HttpResult Put(const std::string& path, const nlohmann::json& body,
                 const std::string& token = "") const;
  HttpResult Delete(const std::string& path, const std::string& token = "") const;

  static std::vector<std::string> Auth(const std::string& token);

 private:
  std::string base_;
};

}  // namespace kenning::testing

#endif  // KENNING_TESTS_SERVER_HTTP_CLIENT_H_
