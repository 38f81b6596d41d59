#ifndef KENNING_REASONING_MEMORY_INDEXER_H_
#define KENNING_REASONING_MEMORY_INDEXER_H_

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

namespace kenning::reasoning {

//! One background thread that builds the HNSW graphs of skills' memories,
//! never on a request: Schedule queues a skill (once, however often it is
//! asked), the thread starts on the first one and runs `build` for each in
//! turn. `build(skill, cancel)` builds and publishes, and returns nullopt
//! when the skill needed no graphs, else whether they were published; it
//! must stop early once `cancel` is set. Thread-safe; the destructor cancels
//! a build under way and joins the thread.
class MemoryIndexer {
 public:
  using Build =
      std::function<std::optional<bool>(const std::string& skill, const std::atomic<bool>& cancel)>;
  explicit MemoryIndexer(Build build) : build_(std::move(build)) {}
  ~MemoryIndexer();
  MemoryIndexer(const MemoryIndexer&) = delete;
  MemoryIndexer& operator=(const MemoryIndexer&) = delete;

  void Schedule(const std::string& skill);
  //! Blocks until nothing is queued or being built.
  void Wait();

  struct Counts {
    uint64_t built = 0, failed = 0;
  };
  Counts counts() const;

 private:
  void Loop();

  const Build build_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::set<std::string> queue_;
  bool busy_ = false, stop_ = false;
  std::atomic<bool> cancel_{false};
  Counts counts_;
  std::thread thread_;
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_MEMORY_INDEXER_H_
