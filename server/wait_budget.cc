#include "server/wait_budget.h"

namespace kenning::server {

WaitBudget::Lease::~Lease() { budget_->Release(caller_); }

StatusOr<std::shared_ptr<WaitBudget::Lease>> WaitBudget::Acquire(const std::string& caller) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = by_caller_.find(caller);
  const size_t held = it == by_caller_.end() ? 0 : it->second;
  if (held >= per_caller_) {
    return ResourceExhaustedError("this token already holds " + std::to_string(held) +
                                  " waits and event streams, the most one token may hold; end "
                                  "one (or wait for it to time out) before opening another");
  }
  if (active_ >= total_) {
    return UnavailableError("the server holds its most waits and event streams (" +
                            std::to_string(total_) + "); retry shortly");
  }
  ++active_;
  ++by_caller_[caller];
  return std::shared_ptr<Lease>(new Lease(this, caller));
}

void WaitBudget::Release(const std::string& caller) {
  std::lock_guard<std::mutex> lock(mu_);
  --active_;
  auto it = by_caller_.find(caller);
  if (it != by_caller_.end() && --it->second == 0) by_caller_.erase(it);
}

size_t WaitBudget::active() const {
  std::lock_guard<std::mutex> lock(mu_);
  return active_;
}

size_t WaitBudget::active(const std::string& caller) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = by_caller_.find(caller);
  return it == by_caller_.end() ? 0 : it->second;
}

}  // namespace kenning::server
