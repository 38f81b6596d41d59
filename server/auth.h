#ifndef KENNING_SERVER_AUTH_H_
#define KENNING_SERVER_AUTH_H_

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "base/status_or.h"
#include "ontology/api_token.h"
#include "ontology/clock.h"
#include "ontology/store.h"
#include "server/auth_failures.h"

namespace kenning::server {

struct AuthOptions {
  //! A verified token is trusted this long without asking the store again;
  //! revocation and expiry take effect within it.
  std::chrono::milliseconds cache_ttl{1000};
  //! Failed attempts one client address may make per window before 429.
  int max_failures = 20;
  std::chrono::seconds failure_window{60};
  //! Addresses whose failures are counted apart (AuthFailures).
  size_t max_addresses = 10'000;
  //! The time failure windows are measured in (Unix ms); tests fix it.
  ontology::Clock clock = ontology::NowUnixMillis;
};

//! Bearer-token authentication against the store, with a short cache of
//! verified tokens and a per-address limit on failed attempts. Only failures
//! are throttled: a valid token is always accepted, whatever else came from
//! its address. Each address's failures in a window are one audit row, handed
//! to `audit` when the window ends (noticed on the next authentication) or at
//! FlushFailures. Thread-safe.
class Authenticator {
 public:
  using AuditSink = std::function<void(ontology::AuditEntry)>;
  //! `audit` empty: failures are limited but not recorded.
  Authenticator(ontology::Store& store, AuthOptions options = {}, AuditSink audit = {});

  //! The token named by an "Authorization: Bearer <token>" header value, for
  //! a request from `client` to `route` ("GET /v1/info", for the audit).
  //! Unauthenticated (missing, malformed, unknown, expired, revoked), or
  //! ResourceExhausted instead when the token is not valid and `client`
  //! failed too often in its current window; then `*retry_after_s` (when
  //! given) is the seconds until that window ends.
  StatusOr<ontology::ApiToken> Authenticate(const std::string& authorization,
                                            const std::string& client, const std::string& route,
                                            int64_t* retry_after_s = nullptr);
  //! Forgets every cached token (after a revocation, so it bites at once).
  void Invalidate();
  //! Ends every failure window now and hands its row to the audit (shutdown).
  void FlushFailures();

 private:
  using Clock = std::chrono::steady_clock;
  struct Cached {
    ontology::ApiToken token;
    Clock::time_point until;
  };
  // Counts a failure; ResourceExhausted when `client` is limited, else
  // Unauthenticated(message).
  Status Refuse(const std::string& client, const std::string& route, AuthFailures::Reason reason,
                int64_t now_ms, const std::string& message, int64_t* retry_after_s);
  void Emit(std::vector<ontology::AuditEntry> rows);

  ontology::Store& store_;
  AuthOptions options_;
  AuditSink audit_;
  std::mutex mu_;
  std::map<std::string, Cached> cache_;  // token hash → token
  AuthFailures failures_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_AUTH_H_
