#ifndef KENNING_SERVER_AUTH_H_
#define KENNING_SERVER_AUTH_H_

#include <chrono>
#include <map>
#include <mutex>
#include <string>

#include "base/status_or.h"
#include "ontology/api_token.h"
#include "ontology/store.h"

namespace kenning::server {

struct AuthOptions {
  //! A verified token is trusted this long without asking the store again;
  //! revocation and expiry take effect within it.
  std::chrono::milliseconds cache_ttl{1000};
  //! Failed attempts one client address may make per window before 429.
  int max_failures = 20;
  std::chrono::seconds failure_window{60};
};

//! Bearer-token authentication against the store, with a short cache of
//! verified tokens and a per-address limit on failed attempts. Thread-safe.
class Authenticator {
 public:
  Authenticator(ontology::Store& store, AuthOptions options = {});

  //! The token named by an "Authorization: Bearer <token>" header value.
  //! Unauthenticated (missing, malformed, unknown, expired, revoked) or
  //! ResourceExhausted when `client` failed too often recently.
  StatusOr<ontology::ApiToken> Authenticate(const std::string& authorization,
                                            const std::string& client);
  //! Forgets every cached token (after a revocation, so it bites at once).
  void Invalidate();

 private:
  using Clock = std::chrono::steady_clock;
  struct Cached {
    ontology::ApiToken token;
    Clock::time_point until;
  };
  struct Failures {
    int count = 0;
    Clock::time_point window_start;
  };
  bool Limited(const std::string& client, Clock::time_point now);
  void Failed(const std::string& client, Clock::time_point now);

  ontology::Store& store_;
  AuthOptions options_;
  std::mutex mu_;
  std::map<std::string, Cached> cache_;  // token hash → token
  std::map<std::string, Failures> failures_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_AUTH_H_
