#ifndef KENNING_SERVER_EVENT_BUS_H_
#define KENNING_SERVER_EVENT_BUS_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

namespace kenning::server {

//! One server-sent event: `type` ("prompt.raised", "prompt.answered",
//! "statement.changed", "assessment") and a JSON object as text.
struct Event {
  uint64_t seq = 0;
  std::string type;
  std::string data_json;
  std::string robot;    //!< for per-robot filtering; empty when not about one robot
  bool remote = false;  //!< another replica published it (server/fleet_sync.h)
};

//! A bounded in-memory history of events with blocking reads by sequence
//! number, so each SSE client keeps its own cursor and a slow client never
//! holds up publishers (it may miss events older than the history).
//! Thread-safe.
class EventBus {
 public:
  explicit EventBus(size_t history = 4096) : history_(history) {}

  uint64_t Publish(std::string type, std::string data_json, std::string robot = "",
                   bool remote = false);
  //! Events with seq > after, waiting up to `timeout` for one; empty on
  //! timeout or after Close.
  std::vector<Event> WaitAfter(uint64_t after, std::chrono::milliseconds timeout);
  uint64_t last_seq() const;
  //! Wakes every waiter for good (server shutdown).
  void Close();
  bool closed() const;

 private:
  const size_t history_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Event> events_;
  uint64_t seq_ = 0;
  bool closed_ = false;
};

//! `events` (in order) without the "assessment" events that a later one of
//! the same robot supersedes: an event stream sends a robot's latest
//! assessment of each interval, so a robot at 10 frames/s loses none and a
//! load generator's thousands a second cost each stream 20 a second (the
//! robot's timeline keeps them all).
std::vector<Event> LatestAssessments(std::vector<Event> events);

}  // namespace kenning::server

#endif  // KENNING_SERVER_EVENT_BUS_H_
