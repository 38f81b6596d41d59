#include "server/event_bus.h"

#include <map>

namespace kenning::server {

uint64_t EventBus::Publish(std::string type, std::string data_json, std::string robot,
                           bool remote) {
  uint64_t seq;
  {
    std::lock_guard<std::mutex> lock(mu_);
    seq = ++seq_;
    events_.push_back({seq, std::move(type), std::move(data_json), std::move(robot), remote});
    while (events_.size() > history_) events_.pop_front();
  }
  cv_.notify_all();
  return seq;
}

std::vector<Event> EventBus::WaitAfter(uint64_t after, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait_for(lock, timeout, [&] { return closed_ || seq_ > after; });
  std::vector<Event> out;
  if (closed_) return out;
  for (const Event& e : events_) {
    if (e.seq > after) out.push_back(e);
  }
  return out;
}

uint64_t EventBus::last_seq() const {
  std::lock_guard<std::mutex> lock(mu_);
  return seq_;
}

void EventBus::Close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
  }
  cv_.notify_all();
}

bool EventBus::closed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return closed_;
}

std::vector<Event> LatestAssessments(std::vector<Event> events) {
  std::map<std::string, uint64_t> latest;  // robot -> seq of its last assessment
  for (const Event& e : events) {
    if (e.type == "assessment") latest[e.robot] = e.seq;
  }
  std::vector<Event> out;
  for (Event& e : events) {
    if (e.type != "assessment" || latest[e.robot] == e.seq) out.push_back(std::move(e));
  }
  return out;
}

}  // namespace kenning::server
