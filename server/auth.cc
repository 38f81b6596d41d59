#include "server/auth.h"

namespace kenning::server {

Authenticator::Authenticator(ontology::Store& store, AuthOptions options, AuditSink audit)
    : store_(store),
      options_(std::move(options)),
      audit_(std::move(audit)),
      failures_(
          {options_.max_failures,
           std::chrono::duration_cast<std::chrono::milliseconds>(options_.failure_window).count(),
           options_.max_addresses}) {}

void Authenticator::Emit(std::vector<ontology::AuditEntry> rows) {
  if (!audit_) return;
  for (ontology::AuditEntry& row : rows) audit_(std::move(row));
}

Status Authenticator::Refuse(const std::string& client, const std::string& route,
                             AuthFailures::Reason reason, int64_t now_ms,
                             const std::string& message, int64_t* retry_after_s) {
  int64_t wait_ms = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    // A request without a token guesses nothing, so it is never limited.
    if (reason != AuthFailures::Reason::kMissing) wait_ms = failures_.LimitedFor(client, now_ms);
    failures_.Record(client, route, wait_ms > 0 ? AuthFailures::Reason::kLimited : reason, now_ms);
  }
  if (wait_ms == 0) return UnauthenticatedError(message);
  const int64_t seconds = (wait_ms + 999) / 1000;
  if (retry_after_s != nullptr) *retry_after_s = seconds;
  return ResourceExhaustedError(
      "too many failed authentication attempts from this address; a valid token is still "
      "accepted, others are refused for " +
      std::to_string(seconds) + " s");
}

StatusOr<ontology::ApiToken> Authenticator::Authenticate(const std::string& authorization,
                                                         const std::string& client,
                                                         const std::string& route,
                                                         int64_t* retry_after_s) {
  const int64_t now_ms = options_.clock();
  std::vector<ontology::AuditEntry> ended;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ended = failures_.Expire(now_ms);
  }
  Emit(std::move(ended));
  static constexpr std::string_view kBearer = "Bearer ";
  if (authorization.empty()) {
    return Refuse(client, route, AuthFailures::Reason::kMissing, now_ms,
                  "this route needs a token: send 'Authorization: Bearer <token>' (create one "
                  "with `kenning token create`)",
                  retry_after_s);
  }
  if (authorization.size() <= kBearer.size() ||
      authorization.compare(0, kBearer.size(), kBearer) != 0) {
    return Refuse(client, route, AuthFailures::Reason::kMalformed, now_ms,
                  "the Authorization header must be 'Bearer <token>'", retry_after_s);
  }
  const std::string text = authorization.substr(kBearer.size());
  const std::string hash = ontology::HashTokenText(text);
  const Clock::time_point now = Clock::now();
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = cache_.find(hash);
    if (it != cache_.end() && it->second.until > now) return it->second.token;
  }
  auto token = store_.VerifyToken(text);
  if (!token.ok()) {
    if (token.status().code() == StatusCode::kUnauthenticated ||
        token.status().code() == StatusCode::kNotFound) {
      return Refuse(client, route, AuthFailures::Reason::kRejected, now_ms,
                    token.status().message(), retry_after_s);
    }
    return token.status();
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (cache_.size() > 10000) cache_.clear();
  cache_[hash] = {*token, now + options_.cache_ttl};
  return *token;
}

void Authenticator::Invalidate() {
  std::lock_guard<std::mutex> lock(mu_);
  cache_.clear();
}

void Authenticator::FlushFailures() {
  std::vector<ontology::AuditEntry> rows;
  {
    std::lock_guard<std::mutex> lock(mu_);
    rows = failures_.Drain();
  }
  Emit(std::move(rows));
}

}  // namespace kenning::server
