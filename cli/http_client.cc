#include "cli/http_client.h"

#include <curl/curl.h>

#include <mutex>

#include <nlohmann/json.hpp>

namespace kenning::cli {
namespace {

size_t OnBody(char* data, size_t size, size_t n, void* out) {
  static_cast<std::string*>(out)->append(data, size * n);
  return size * n;
}

}  // namespace

HttpClient::HttpClient(std::string base_url) : base_(std::move(base_url)) {
  while (!base_.empty() && base_.back() == '/') base_.pop_back();
}

StatusOr<HttpResponse> HttpClient::Request(const std::string& method, const std::string& path,
                                           const std::string& body, const std::string& content_type,
                                           const std::string& token, long timeout_ms) const {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
  CURL* curl = curl_easy_init();
  if (curl == nullptr) return InternalError("cannot create a curl handle");
  const std::string url = base_ + path;
  HttpResponse response;
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_CUSTOMREQUEST, method.c_str());
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, timeout_ms);
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  if (method == "POST" || method == "PUT" || !body.empty()) {
    curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body.data());
    curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
  }
  curl_slist* headers = curl_slist_append(nullptr, "Expect:");  // no 100-continue round trip
  if (!content_type.empty()) {
    headers = curl_slist_append(headers, ("Content-Type: " + content_type).c_str());
  }
  if (!token.empty())
    headers = curl_slist_append(headers, ("Authorization: Bearer " + token).c_str());
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, OnBody);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &response.body);
  const CURLcode code = curl_easy_perform(curl);
  if (code == CURLE_OK) curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &response.status);
  curl_slist_free_all(headers);
  curl_easy_cleanup(curl);
  if (code != CURLE_OK) {
    return UnavailableError(method + " " + url + ": " + curl_easy_strerror(code) +
                            " (is kenning serving there? see --url)");
  }
  return response;
}

std::string HttpClient::Escape(const std::string& value) {
  char* escaped = curl_easy_escape(nullptr, value.data(), static_cast<int>(value.size()));
  if (escaped == nullptr) return value;
  std::string out(escaped);
  curl_free(escaped);
  return out;
}

Status HttpError(const std::string& what, const HttpResponse& r) {
  const nlohmann::json j = nlohmann::json::parse(r.body, nullptr, /*allow_exceptions=*/false);
  std::string detail = r.body.substr(0, 200);
  if (j.is_object() && j.contains("detail") && j["detail"].is_string()) {
    detail = j["detail"].get<std::string>();
  }
  const std::string message = what + ": HTTP " + std::to_string(r.status) + ": " + detail;
  if (r.status == 401) return UnauthenticatedError(message + " (check the token)");
  if (r.status == 403) return PermissionDeniedError(message + " (check the token's role)");
  if (r.status == 404) return NotFoundError(message);
  if (r.status == 400 || r.status == 422) return InvalidArgumentError(message);
  return UnavailableError(message);
}

}  // namespace kenning::cli
