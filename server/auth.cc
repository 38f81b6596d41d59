#include "server/auth.h"

namespace kenning::server {

Authenticator::Authenticator(ontology::Store& store, AuthOptions options)
    : store_(store), options_(options) {}

bool Authenticator::Limited(const std::string& client, Clock::time_point now) {
  auto it = failures_.find(client);
  if (it == failures_.end()) return false;
  if (now - it->second.window_start > options_.failure_window) {
    failures_.erase(it);
    return false;
  }
  return it->second.count >= options_.max_failures;
}

void Authenticator::Failed(const std::string& client, Clock::time_point now) {
  Failures& f = failures_[client];
  if (f.count == 0 || now - f.window_start > options_.failure_window) {
    f.count = 0;
    f.window_start = now;
  }
  ++f.count;
  if (failures_.size() > 100000) failures_.clear();  // bounded under address spraying
}

StatusOr<ontology::ApiToken> Authenticator::Authenticate(const std::string& authorization,
                                                         const std::string& client) {
  const Clock::time_point now = Clock::now();
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (Limited(client, now)) {
      return ResourceExhaustedError(
          "too many failed authentication attempts from this address; wait a minute and "
          "retry with a valid token");
    }
  }
  static constexpr std::string_view kBearer = "Bearer ";
  if (authorization.empty()) {
    return UnauthenticatedError(
        "this route needs a token: send 'Authorization: Bearer <token>' (create one with "
        "`kenning token create`)");
  }
  if (authorization.size() <= kBearer.size() ||
      authorization.compare(0, kBearer.size(), kBearer) != 0) {
    std::lock_guard<std::mutex> lock(mu_);
    Failed(client, now);
    return UnauthenticatedError("the Authorization header must be 'Bearer <token>'");
  }
  const std::string text = authorization.substr(kBearer.size());
  const std::string hash = ontology::HashTokenText(text);
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = cache_.find(hash);
    if (it != cache_.end() && it->second.until > now) return it->second.token;
  }
  auto token = store_.VerifyToken(text);
  std::lock_guard<std::mutex> lock(mu_);
  if (!token.ok()) {
    if (token.status().code() == StatusCode::kUnauthenticated ||
        token.status().code() == StatusCode::kNotFound) {
      Failed(client, now);
      return UnauthenticatedError(token.status().message());
    }
    return token.status();
  }
  if (cache_.size() > 10000) cache_.clear();
  cache_[hash] = {*token, now + options_.cache_ttl};
  return *token;
}

void Authenticator::Invalidate() {
  std::lock_guard<std::mutex> lock(mu_);
  cache_.clear();
}

}  // namespace kenning::server
