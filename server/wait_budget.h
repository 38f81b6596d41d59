#ifndef KENNING_SERVER_WAIT_BUDGET_H_
#define KENNING_SERVER_WAIT_BUDGET_H_

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "base/status_or.h"

namespace kenning::server {

//! Bounds the requests that hold a connection thread while they wait (prompt
//! long-polls and event streams): each caller may hold `per_caller` of them
//! and everybody together `total`, so waits can never take the threads that
//! ordinary requests (assessments, /healthz) need. Thread-safe.
class WaitBudget {
 public:
  //! Held while one wait runs; gives its place back when destroyed.
  class Lease {
   public:
    ~Lease();
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;

   private:
    friend class WaitBudget;
    Lease(WaitBudget* budget, std::string caller) : budget_(budget), caller_(std::move(caller)) {}
    WaitBudget* budget_;
    std::string caller_;
  };

  WaitBudget(size_t per_caller, size_t total) : per_caller_(per_caller), total_(total) {}

  //! A lease for `caller` (one key per token), or ResourceExhausted saying
  //! which bound was reached: `per_caller` (the caller should end a wait
  //! first) or `total` (the server is full; retry shortly). The budget must
  //! outlive every lease.
  StatusOr<std::shared_ptr<Lease>> Acquire(const std::string& caller);
  //! Waits held now, in all and by `caller`.
  size_t active() const;
  size_t active(const std::string& caller) const;
  size_t per_caller() const { return per_caller_; }
  size_t total() const { return total_; }

 private:
  void Release(const std::string& caller);

  const size_t per_caller_;
  const size_t total_;
  mutable std::mutex mu_;
  size_t active_ = 0;
  std::map<std::string, size_t> by_caller_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_WAIT_BUDGET_H_
