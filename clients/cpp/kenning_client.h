#ifndef KENNING_CLIENTS_CPP_KENNING_CLIENT_H_
#define KENNING_CLIENTS_CPP_KENNING_CLIENT_H_

// A small C++ client of kenning's REST API for robots (docs/api.md): assess
// a frame or a batch, wait for a prompt's answer, answer one (an expert's
// token), with retries on 429 and 503 that honour Retry-After. Depends on
// libcurl and nlohmann/json only; answers are the server's JSON as it is.

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace kenning::client {

//! A request kenning refused (an RFC 9457 problem), or that never got an
//! answer (status 0, type "unreachable").
class Error : public std::runtime_error {
 public:
  Error(long status, std::string type, std::string detail, std::string field = "");
  long status() const { return status_; }
  const std::string& type() const { return type_; }  //!< e.g. "/problems/not-found"
  const std::string& detail() const { return detail_; }
  const std::string& field() const { return field_; }  //!< the input it names, or ""

 private:
  long status_;
  std::string type_, detail_, field_;
};

struct ClientOptions {
  std::string url = "http://127.0.0.1:8080";  //!< no trailing slash needed
  std::string token;                          //!< a robot's (or an expert's for Answer)
  std::string robot;                          //!< the robot frames are sent as
  std::string skill;                          //!< "" for the default skill
  //! Tries per request: a 429 or 503 answer, or no answer at all, is tried
  //! again after the server's Retry-After (seconds) or else after
  //! backoff × 2^(try−1), with ±25% jitter, capped at max_backoff.
  int attempts = 5;
  std::chrono::milliseconds backoff{200};
  std::chrono::milliseconds max_backoff{10000};
  std::chrono::milliseconds timeout{30000};  //!< per try, beyond a long-poll's own wait
  //! How the client waits between tries (tests can count the waits).
  std::function<void(std::chrono::milliseconds)> sleep;
};

//! One frame of a batch: an embedding, or image bytes (JPEG/PNG).
struct Frame {
  std::vector<float> embedding;
  std::string image;
};

//! Thread-safe: each call uses its own connection.
class Client {
 public:
  explicit Client(ClientOptions options);

  //! POST /v1/assess with the embedding; the assessment JSON.
  nlohmann::json AssessEmbedding(const std::vector<float>& embedding,
                                 const std::string& session = "") const;
  //! POST /v1/assess with JPEG or PNG bytes as the raw body.
  nlohmann::json AssessImage(const std::string& image, const std::string& session = "") const;
  //! POST /v1/assess/batch; {"assessments": [...]} in the frames' order.
  nlohmann::json AssessBatch(const std::vector<Frame>& frames,
                             const std::string& session = "") const;
  //! Long-polls GET /v1/prompts/{id}?wait= (at most `poll` a request) until
  //! the prompt is answered, it timed out (its skill's prompt timeout:
  //! "timed_out" true, "fallback" the action its robot is told), or
  //! `timeout` passed; the prompt JSON ("status" "pending" in the last two).
  nlohmann::json WaitForAnswer(int64_t prompt_id,
                               std::chrono::seconds timeout = std::chrono::seconds(60),
                               std::chrono::seconds poll = std::chrono::seconds(30)) const;
  //! POST /v1/prompts/{id}/answer (an expert's token); {"prompt", "propagated"}.
  nlohmann::json Answer(int64_t prompt_id, bool competent, const std::string& comment = "") const;

  //! Any request: `body` JSON (null: none); the answer's JSON. Throws Error
  //! for a status of 400 or above once retries are spent.
  nlohmann::json Call(const std::string& method, const std::string& path,
                      const nlohmann::json& body = nullptr) const;

  //! A query-string value percent-encoded.
  static std::string Escape(const std::string& value);

 private:
  struct Reply {
    long status = 0;
    std::string body;
    std::optional<long> retry_after_s;
  };
  nlohmann::json Send(const std::string& method, const std::string& path, const std::string& body,
                      const std::string& content_type, std::chrono::milliseconds extra) const;
  Reply Once(const std::string& method, const std::string& path, const std::string& body,
             const std::string& content_type, std::chrono::milliseconds timeout) const;
  std::string AssessPath(const std::string& base, const std::string& session) const;

  ClientOptions options_;
};

}  // namespace kenning::client

#endif  // KENNING_CLIENTS_CPP_KENNING_CLIENT_H_
