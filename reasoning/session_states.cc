#include "reasoning/session_states.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace kenning::reasoning {

SessionStates::State& SessionStates::Touch(const std::string& key) {
  State* state = &states_[key];
  state->touched = ++clock_;
  if (states_.size() <= capacity_) return *state;
  const size_t keep = capacity_ - capacity_ / 8;  // ≥ 1 since capacity_ ≥ 1
  std::vector<uint64_t> touched;
  touched.reserve(states_.size());
  for (const auto& [k, s] : states_) touched.push_back(s.touched);
  std::nth_element(touched.begin(), touched.end() - keep, touched.end());
  const uint64_t oldest_kept = *(touched.end() - keep);
  std::erase_if(states_, [&](const auto& entry) { return entry.second.touched < oldest_kept; });
  return states_.at(key);  // touched last, so kept
}

void SessionStates::SetEndpoint(const std::string& key, Endpoint endpoint) {
  std::lock_guard<std::mutex> lock(mu_);
  Touch(key).endpoint = std::move(endpoint);
}

void SessionStates::Record(const std::string& key, Action action,
                           std::optional<Endpoint> endpoint) {
  std::lock_guard<std::mutex> lock(mu_);
  State& state = Touch(key);
  state.action = action;
  if (endpoint) state.endpoint = std::move(endpoint);
}

std::optional<Endpoint> SessionStates::LastEndpoint(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = states_.find(key);
  return it == states_.end() ? std::nullopt : it->second.endpoint;
}

std::optional<Action> SessionStates::LastAction(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = states_.find(key);
  return it == states_.end() ? std::nullopt : it->second.action;
}

void SessionStates::Forget(const std::string& key) {
  std::lock_guard<std::mutex> lock(mu_);
  states_.erase(key);
}

size_t SessionStates::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return states_.size();
}

}  // namespace kenning::reasoning
