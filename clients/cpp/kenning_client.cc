#include "clients/cpp/kenning_client.h"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <mutex>
#include <random>
#include <thread>

namespace kenning::client {
namespace {

using nlohmann::json;

size_t OnBody(char* data, size_t size, size_t n, void* out) {
  static_cast<std::string*>(out)->append(data, size * n);
  return size * n;
}

// Collects the Retry-After header (seconds) of the final response.
size_t OnHeader(char* data, size_t size, size_t n, void* out) {
  std::string line(data, size * n);
  auto* retry = static_cast<std::optional<long>*>(out);
  if (line.rfind("HTTP/", 0) == 0) retry->reset();  // a new response (after 100, redirects)
  std::string lower = line;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (lower.rfind("retry-after:", 0) == 0) {
    const long seconds = std::strtol(line.c_str() + 12, nullptr, 10);
    if (seconds >= 0) *retry = seconds;
  }
  return size * n;
}

std::string Base64(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t left = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k) {
      v = (v << 8) | (k < left ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (size_t k = 0; k < 4; ++k) {
      out += k <= left ? kAlphabet[(v >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return out;
}

std::string ContentType(const std::string& image) {
  return image.size() >= 4 && image.compare(0, 4, "\x89PNG") == 0 ? "image/png" : "image/jpeg";
}

Error FromReply(long status, const std::string& body) {
  const json j = json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_object()) {
    return Error(
        status, j.value("type", ""), j.value("detail", body.substr(0, 200)),
        j.contains("field") && j["field"].is_string() ? j["field"].get<std::string>() : "");
  }
  return Error(status, "", body.substr(0, 200));
}

}  // namespace

Error::Error(long status, std::string type, std::string detail, std::string field)
    : std::runtime_error("HTTP " + std::to_string(status) + (type.empty() ? "" : " " + type) +
                         ": " + detail),
      status_(status),
      type_(std::move(type)),
      detail_(std::move(detail)),
      field_(std::move(field)) {}

Client::Client(ClientOptions options) : options_(std::move(options)) {
  while (!options_.url.empty() && options_.url.back() == '/') options_.url.pop_back();
  if (options_.attempts < 1) options_.attempts = 1;
  if (!options_.sleep) {
    options_.sleep = [](std::chrono::milliseconds d) { std::this_thread::sleep_for(d); };
  }
}

std::string Client::Escape(const std::string& value) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : value) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

Client::Reply Client::Once(const std::string& method, const std::string& path,
                           const std::string& body, const std::string& content_type,
                           std::chrono::milliseconds timeout) const {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
  Reply reply;
  CURL* curl = curl_easy_init();
  if (curl == nullptr) return reply;
  const std::string url = options_.url + path;
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_CUSTOMREQUEST, method.c_str());
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, static_cast<long>(timeout.count()));
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  if (method != "GET" && method != "DELETE") {
    curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body.data());
    curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
  }
  curl_slist* headers = curl_slist_append(nullptr, "Expect:");  // no 100-continue round trip
  if (!content_type.empty()) {
    headers = curl_slist_append(headers, ("Content-Type: " + content_type).c_str());
  }
  if (!options_.token.empty()) {
    headers = curl_slist_append(headers, ("Authorization: Bearer " + options_.token).c_str());
  }
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, OnBody);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &reply.body);
  curl_easy_setopt(curl, CURLOPT_HEADERFUNCTION, OnHeader);
  curl_easy_setopt(curl, CURLOPT_HEADERDATA, &reply.retry_after_s);
  const CURLcode code = curl_easy_perform(curl);
  if (code == CURLE_OK) {
    curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &reply.status);
  } else {
    reply.body = method + " " + url + ": " + curl_easy_strerror(code);
  }
  curl_slist_free_all(headers);
  curl_easy_cleanup(curl);
  return reply;
}

json Client::Send(const std::string& method, const std::string& path, const std::string& body,
                  const std::string& content_type, std::chrono::milliseconds extra) const {
  thread_local std::mt19937 jitter(std::random_device{}());
  Reply reply;
  for (int attempt = 1;; ++attempt) {
    reply = Once(method, path, body, content_type, options_.timeout + extra);
    const bool again = reply.status == 0 || reply.status == 429 || reply.status == 503;
    if (!again || attempt == options_.attempts) break;
    std::chrono::milliseconds wait;
    if (reply.retry_after_s) {
      wait = std::chrono::seconds(*reply.retry_after_s);
    } else {
      const std::chrono::milliseconds doubled = options_.backoff * (int64_t{1} << (attempt - 1));
      const std::chrono::milliseconds base = std::min(options_.max_backoff, doubled);
      std::uniform_real_distribution<double> spread(0.75, 1.25);
      wait = std::chrono::milliseconds(static_cast<int64_t>(base.count() * spread(jitter)));
    }
    options_.sleep(std::min(wait, options_.max_backoff));
  }
  if (reply.status == 0) throw Error(0, "unreachable", reply.body + " (is kenning serving there?)");
  if (reply.status >= 400) throw FromReply(reply.status, reply.body);
  json j = json::parse(reply.body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw Error(reply.status, "", "the answer is not JSON");
  return j;
}

json Client::Call(const std::string& method, const std::string& path, const json& body) const {
  return Send(method, path, body.is_null() ? "" : body.dump(),
              body.is_null() ? "" : "application/json", std::chrono::milliseconds(0));
}

std::string Client::AssessPath(const std::string& base, const std::string& session) const {
  std::string path = base + "?robot=" + Escape(options_.robot);
  if (!options_.skill.empty()) path += "&skill=" + Escape(options_.skill);
  if (!session.empty()) path += "&session=" + Escape(session);
  return path;
}

json Client::AssessEmbedding(const std::vector<float>& embedding,
                             const std::string& session) const {
  json body = {{"robot", options_.robot}, {"embedding", embedding}};
  if (!options_.skill.empty()) body["skill"] = options_.skill;
  if (!session.empty()) body["session"] = session;
  return Call("POST", "/v1/assess", body);
}

json Client::AssessImage(const std::string& image, const std::string& session) const {
  return Send("POST", AssessPath("/v1/assess", session), image, ContentType(image),
              std::chrono::milliseconds(0));
}

json Client::AssessBatch(const std::vector<Frame>& frames, const std::string& session) const {
  json list = json::array();
  for (const Frame& f : frames) {
    list.push_back(f.image.empty() ? json{{"embedding", f.embedding}}
                                   : json{{"image", Base64(f.image)}});
  }
  json body = {{"robot", options_.robot}, {"frames", std::move(list)}};
  if (!options_.skill.empty()) body["skill"] = options_.skill;
  if (!session.empty()) body["session"] = session;
  return Call("POST", "/v1/assess/batch", body);
}

json Client::WaitForAnswer(int64_t prompt_id, std::chrono::seconds timeout,
                           std::chrono::seconds poll) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    // Whole seconds left, rounded: a 1 s timeout asks for a 1 s wait.
    const auto left =
        std::chrono::round<std::chrono::seconds>(deadline - std::chrono::steady_clock::now());
    const int64_t wait = std::max<int64_t>(0, std::min(poll, left).count());
    json p =
        Send("GET", "/v1/prompts/" + std::to_string(prompt_id) + "?wait=" + std::to_string(wait),
             "", "", std::chrono::seconds(wait));
    if (p.value("status", "") != "pending" || p.value("timed_out", false) || wait == 0 ||
        std::chrono::steady_clock::now() >= deadline) {
      return p;
    }
  }
}

json Client::Answer(int64_t prompt_id, bool competent, const std::string& comment) const {
  return Call("POST", "/v1/prompts/" + std::to_string(prompt_id) + "/answer",
              {{"competent", competent}, {"comment", comment}});
}

}  // namespace kenning::client
