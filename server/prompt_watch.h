#ifndef KENNING_SERVER_PROMPT_WATCH_H_
#define KENNING_SERVER_PROMPT_WATCH_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

namespace kenning::server {

//! Wakes the long-polls on one prompt when that prompt changes, and no
//! others: a thousand robots waiting on their own prompts cost nothing while
//! frames are assessed. Thread-safe.
class PromptWatch {
 public:
  using Clock = std::chrono::steady_clock;

  //! One waiter's registration. Take it before reading the prompt, so that a
  //! change landing between the read and the wait is not missed.
  class Ticket {
   public:
    ~Ticket();
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;

   private:
    friend class PromptWatch;
    Ticket(PromptWatch* watch, int64_t id, uint64_t seen) : watch_(watch), id_(id), seen_(seen) {}
    PromptWatch* watch_;
    int64_t id_;
    uint64_t seen_;  // the prompt's change count when last woken
  };

  //! Registers a waiter on `prompt_id`; the watch must outlive the ticket.
  std::unique_ptr<Ticket> Watch(int64_t prompt_id);
  //! Blocks until the prompt changed since the ticket was taken (or since
  //! this returned true last), `until` passes, or Close. True when it changed.
  bool Wait(Ticket& ticket, Clock::time_point until);
  //! The prompt changed (answered): wakes its waiters only.
  void Notify(int64_t prompt_id);
  //! Wakes every waiter for good (server shutdown).
  void Close();
  bool closed() const;
  //! Waiters registered now.
  size_t waiters() const;

 private:
  struct Slot {
    std::condition_variable cv;
    uint64_t changes = 0;
    size_t waiters = 0;
  };
  void Forget(int64_t id);

  mutable std::mutex mu_;
  std::map<int64_t, Slot> slots_;  // node-based: a Slot stays put while waited on
  size_t waiters_ = 0;
  bool closed_ = false;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_PROMPT_WATCH_H_
