#ifndef KENNING_BASE_ELASTIC_POOL_H_
#define KENNING_BASE_ELASTIC_POOL_H_

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>

namespace kenning {

//! Runs tasks on threads it starts when every thread it has is busy, up to
//! `max_threads`, and lets go of threads idle for `idle_timeout` beyond the
//! `min_threads` it keeps. An HTTP server that gives each open connection a
//! thread then pays for the connections it has, not for the most it may
//! have. Past `max_threads` tasks wait in arrival order. Thread-safe.
class ElasticPool {
 public:
  struct Options {
    size_t min_threads = 8;
    size_t max_threads = 4096;
    std::chrono::milliseconds idle_timeout{30000};
  };

  explicit ElasticPool(Options options);
  //! Shutdown().
  ~ElasticPool();
  ElasticPool(const ElasticPool&) = delete;
  ElasticPool& operator=(const ElasticPool&) = delete;

  //! Runs `task` on an idle thread, a new one, or once one is free. Ignored
  //! after Shutdown.
  void Enqueue(std::function<void()> task);
  //! Runs the tasks already queued, then returns once every thread has
  //! ended. Idempotent.
  void Shutdown();

  size_t threads() const;  //!< threads now, busy and idle
  size_t busy() const;     //!< threads running a task now
  size_t queued() const;   //!< tasks waiting for a thread

 private:
  void Start();
  void Work();

  const Options options_;
  mutable std::mutex mu_;
  std::condition_variable work_cv_;  // a task is queued, or shutdown
  std::condition_variable done_cv_;  // a thread ended
  std::deque<std::function<void()>> tasks_;
  size_t threads_ = 0;
  size_t idle_ = 0;
  bool shutdown_ = false;
};

}  // namespace kenning

#endif  // KENNING_BASE_ELASTIC_POOL_H_
