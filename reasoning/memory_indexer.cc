#include "reasoning/memory_indexer.h"

namespace kenning::reasoning {

MemoryIndexer::~MemoryIndexer() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cancel_ = true;
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void MemoryIndexer::Schedule(const std::string& skill) {
  std::lock_guard<std::mutex> lock(mu_);
  if (stop_) return;
  queue_.insert(skill);
  if (!thread_.joinable()) thread_ = std::thread([this] { Loop(); });
  cv_.notify_all();
}

void MemoryIndexer::Loop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    const std::string skill = *queue_.begin();
    queue_.erase(queue_.begin());
    busy_ = true;
    lock.unlock();
    const std::optional<bool> published = build_(skill, cancel_);
    lock.lock();
    if (published) ++(*published ? counts_.built : counts_.failed);
    busy_ = false;
    cv_.notify_all();
  }
}

void MemoryIndexer::Wait() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return stop_ || (queue_.empty() && !busy_); });
}

MemoryIndexer::Counts MemoryIndexer::counts() const {
  std::lock_guard<std::mutex> lock(mu_);
  return counts_;
}

}  // namespace kenning::reasoning
