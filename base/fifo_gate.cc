#include "base/fifo_gate.h"

#include <algorithm>

namespace kenning {

FifoGate::FifoGate(size_t slots) : slots_(std::max<size_t>(1, slots)), free_(slots_) {}

FifoGate::Pass::Pass(FifoGate& gate) : gate_(gate) { gate_.Enter(); }
FifoGate::Pass::~Pass() { gate_.Leave(); }

size_t FifoGate::waiting() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queue_.size();
}

void FifoGate::Enter() {
  std::unique_lock<std::mutex> lock(mu_);
  if (free_ > 0 && queue_.empty()) {
    --free_;
    return;
  }
  auto me = std::make_shared<Waiter>();
  queue_.push_back(me);
  me->cv.wait(lock, [&me] { return me->admitted; });
}

void FifoGate::Leave() {
  std::shared_ptr<Waiter> next;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (queue_.empty()) {
      ++free_;
      return;
    }
    // The slot passes straight to the first waiter (it is not freed, so no
    // newcomer can take it first).
    next = std::move(queue_.front());
    queue_.pop_front();
    next->admitted = true;
  }
  next->cv.notify_one();
}

}  // namespace kenning
