#ifndef KENNING_REASONING_SESSION_STATES_H_
#define KENNING_REASONING_SESSION_STATES_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "reasoning/decision.h"
#include "reasoning/propagation.h"

namespace kenning::reasoning {

//! What the competence service remembers of each robot session (key: skill,
//! robot, session): its last endpoint, the previous answer or confidently
//! known frame that a later answer propagates from (reasoning/propagation.h),
//! and the action its last frame was told (MethodConfig::stop_hold). At most
//! `capacity` sessions are kept; past it the least recently updated are
//! dropped (down to 7/8 of it at once, so a stream of new sessions costs one
//! pass over the map per capacity/8 of them), and a dropped session starts
//! afresh. Thread-safe: every call takes the one mutex, never across another
//! lock's wait.
class SessionStates {
 public:
  explicit SessionStates(size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  void SetEndpoint(const std::string& key, Endpoint endpoint);
  //! The frame's action, and its endpoint when it has one, in one update.
  void Record(const std::string& key, Action action, std::optional<Endpoint> endpoint);
  std::optional<Endpoint> LastEndpoint(const std::string& key) const;
  std::optional<Action> LastAction(const std::string& key) const;
  //! Forgets the session (after a retraction its endpoint may be the answer).
  void Forget(const std::string& key);
  size_t size() const;

 private:
  struct State {
    std::optional<Endpoint> endpoint;
    std::optional<Action> action;
    uint64_t touched = 0;  // clock_ when last updated
  };
  // The session's state, marked as just updated (mu_ held).
  State& Touch(const std::string& key);

  const size_t capacity_;
  mutable std::mutex mu_;
  std::map<std::string, State> states_;
  uint64_t clock_ = 0;
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_SESSION_STATES_H_
