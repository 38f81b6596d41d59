#ifndef KENNING_SERVER_AUTH_FAILURES_H_
#define KENNING_SERVER_AUTH_FAILURES_H_

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ontology/audit_record.h"

namespace kenning::server {

//! Failed authentications per client address and window, for two purposes:
//! the limit on guessing tokens, and the audit, where each address's window
//! becomes ONE `auth.fail` row (count, first and last time, routes, reasons)
//! when it ends, so failures cannot grow the append-only trail a row each.
//!
//! A window starts at an address's first failure and lasts `window_ms`.
//! Bounded: at most `max_addresses` windows are open at once. Windows end in
//! the order they began, so ended ones are always the first to go; when every
//! slot holds a window still open, a new address is counted in one shared
//! overflow window (actor "*"), limited like an address. An address is never
//! evicted before its window ends, so spraying addresses cannot lift a limit.
//! Not thread-safe: the Authenticator holds its lock around every call.
class AuthFailures {
 public:
  struct Options {
    int64_t max_failures = 20;      //!< guesses per window before the address is limited
    int64_t window_ms = 60'000;     //!< length of a window
    size_t max_addresses = 10'000;  //!< open windows kept apart; the rest share one
  };
  enum class Reason {
    kMissing,    //!< no Authorization header (not a guess: never limited)
    kMalformed,  //!< not "Bearer <token>"
    kRejected,   //!< unknown, expired or revoked token
    kLimited,    //!< refused with 429 without a verdict on the token
  };
  //! The actor of the shared overflow window's row.
  static constexpr char kOverflowActor[] = "*";

  explicit AuthFailures(Options options) : options_(options) {}

  //! Milliseconds until the window that counts `client` ends if that window
  //! holds max_failures guesses already; 0 when `client` may still guess.
  //! Call Expire(now_ms) first.
  int64_t LimitedFor(const std::string& client, int64_t now_ms);
  //! Counts one failure of `client` on `route` ("GET /v1/info").
  //! Call Expire(now_ms) first.
  void Record(const std::string& client, const std::string& route, Reason reason, int64_t now_ms);
  //! Ends the windows that are over at `now_ms`; their audit rows, oldest first.
  std::vector<ontology::AuditEntry> Expire(int64_t now_ms);
  //! Ends every window (at shutdown); their audit rows.
  std::vector<ontology::AuditEntry> Drain();
  //! Windows open now, the overflow window not included.
  size_t addresses() const { return windows_.size(); }

 private:
  struct Window {
    int64_t start_ms = 0, last_ms = 0;
    int64_t count = 0, guesses = 0;
    std::array<int64_t, 4> reasons{};
    std::map<std::string, int64_t> routes;  // bounded by the route table
  };
  // The window counting `client`, or null when it has none; `create` opens one.
  Window* Find(const std::string& client, int64_t now_ms, bool create);
  ontology::AuditEntry Row(const std::string& client, const Window& w) const;

  Options options_;
  std::unordered_map<std::string, Window> windows_;
  std::deque<std::pair<int64_t, std::string>> order_;  // (start, client), oldest first
  std::optional<Window> overflow_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_AUTH_FAILURES_H_
