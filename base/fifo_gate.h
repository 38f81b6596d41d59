#ifndef KENNING_BASE_FIFO_GATE_H_
#define KENNING_BASE_FIFO_GATE_H_

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>

namespace kenning {

//! At most `slots` holders at a time, admitted strictly in arrival order: a
//! freed slot goes to the longest waiter, never to a newcomer. With more
//! request threads than cores, CPU-bound requests time-sliced together all
//! finish late; admitted in order, each waits for the ones before it and then
//! runs alone on its core, so the latencies stay close to their median.
//! Thread-safe.
class FifoGate {
 public:
  explicit FifoGate(size_t slots);
  FifoGate(const FifoGate&) = delete;
  FifoGate& operator=(const FifoGate&) = delete;

  //! Holds a slot from construction to destruction.
  class Pass {
   public:
    explicit Pass(FifoGate& gate);
    ~Pass();
    Pass(const Pass&) = delete;
    Pass& operator=(const Pass&) = delete;

   private:
    FifoGate& gate_;
  };

  size_t slots() const { return slots_; }
  //! Threads queued for a slot now.
  size_t waiting() const;

 private:
  // Shared between the waiting thread and the one that admits it, which
  // wakes it after letting go of the lock (so the woken thread does not
  // block on the lock at once) and so must keep it alive until then.
  struct Waiter {
    std::condition_variable cv;
    bool admitted = false;
  };
  void Enter();
  void Leave();

  const size_t slots_;
  mutable std::mutex mu_;
  size_t free_;
  std::deque<std::shared_ptr<Waiter>> queue_;
};

}  // namespace kenning

#endif  // KENNING_BASE_FIFO_GATE_H_
