#include "base/elastic_pool.h"

#include <algorithm>
#include <thread>

namespace kenning {

ElasticPool::ElasticPool(Options options) : options_(options) {
  std::lock_guard<std::mutex> lock(mu_);
  for (size_t i = 0; i < std::min(options_.min_threads, options_.max_threads); ++i) Start();
}

ElasticPool::~ElasticPool() { Shutdown(); }

void ElasticPool::Enqueue(std::function<void()> task) {
  std::lock_guard<std::mutex> lock(mu_);
  if (shutdown_) return;
  tasks_.push_back(std::move(task));
  // Each idle thread takes one task; start a thread for every task beyond
  // them, while the bound allows.
  if (tasks_.size() > idle_ && threads_ < std::max<size_t>(options_.max_threads, 1)) {
    Start();
  } else {
    work_cv_.notify_one();
  }
}

// Called with mu_ held. A thread counts as idle from its start, so tasks
// enqueued before it runs do not start more threads than they need.
void ElasticPool::Start() {
  ++threads_;
  ++idle_;
  std::thread([this] { Work(); }).detach();
}

void ElasticPool::Work() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    const bool woken = work_cv_.wait_for(lock, options_.idle_timeout,
                                         [this] { return shutdown_ || !tasks_.empty(); });
    if (tasks_.empty() && (shutdown_ || (!woken && threads_ > options_.min_threads))) break;
    if (tasks_.empty()) continue;
    std::function<void()> task = std::move(tasks_.front());
    tasks_.pop_front();
    --idle_;
    lock.unlock();
    task();
    task = nullptr;  // its captures go before the lock is taken again
    lock.lock();
    ++idle_;
  }
  --idle_;
  --threads_;
  done_cv_.notify_all();
}

void ElasticPool::Shutdown() {
  std::unique_lock<std::mutex> lock(mu_);
  shutdown_ = true;
  work_cv_.notify_all();
  done_cv_.wait(lock, [this] { return threads_ == 0; });
}

size_t ElasticPool::threads() const {
  std::lock_guard<std::mutex> lock(mu_);
  return threads_;
}

size_t ElasticPool::busy() const {
  std::lock_guard<std::mutex> lock(mu_);
  return threads_ - idle_;
}

size_t ElasticPool::queued() const {
  std::lock_guard<std::mutex> lock(mu_);
  return tasks_.size();
}

}  // namespace kenning
