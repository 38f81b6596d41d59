#include "base/elastic_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace kenning {
namespace {

using namespace std::chrono_literals;

// Tasks that block until Release(), so a test decides when they end.
class Blocker {
 public:
  std::function<void()> Task() {
    return [this] {
      std::unique_lock<std::mutex> lock(mu_);
      ++running_;
      cv_.wait(lock, [this] { return released_; });
      ++ended_;
    };
  }
  void Release() {
    std::lock_guard<std::mutex> lock(mu_);
    released_ = true;
    cv_.notify_all();
  }
  int ended() {
    std::lock_guard<std::mutex> lock(mu_);
    return ended_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool released_ = false;
  int running_ = 0;
  int ended_ = 0;
};

// Polls `done` until it holds or 20 s pass (a deadline, not a timing claim).
template <typename F>
bool Eventually(F done) {
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!done() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(1ms);
  return done();
}

TEST(ElasticPoolTest, RunsEveryTaskBeforeShutdownReturns) {
  std::atomic<int> ran{0};
  ElasticPool pool({.min_threads = 2, .max_threads = 4});
  for (int i = 0; i < 100; ++i) pool.Enqueue([&ran] { ++ran; });
  pool.Shutdown();
  EXPECT_EQ(ran.load(), 100);
  EXPECT_EQ(pool.threads(), 0u);
  pool.Enqueue([&ran] { ++ran; });  // ignored after shutdown
  EXPECT_EQ(ran.load(), 100);
}

// Six tasks that block on a pool of at most four: four threads run four of
// them and two wait; once released, all six run, the queued ones too.
TEST(ElasticPoolTest, GrowsWithTheBusyTasksUpToItsBoundAndQueuesTheRest) {
  Blocker blocker;
  ElasticPool pool({.min_threads = 1, .max_threads = 4});
  EXPECT_EQ(pool.threads(), 1u);
  for (int i = 0; i < 6; ++i) pool.Enqueue(blocker.Task());
  ASSERT_TRUE(Eventually([&] { return pool.busy() == 4 && pool.queued() == 2; }))
      << "busy " << pool.busy() << ", queued " << pool.queued();
  EXPECT_EQ(pool.threads(), 4u);
  blocker.Release();
  pool.Shutdown();
  EXPECT_EQ(blocker.ended(), 6);
}

TEST(ElasticPoolTest, IdleThreadsBeyondTheMinimumAreLetGo) {
  Blocker blocker;
  ElasticPool pool({.min_threads = 1, .max_threads = 8, .idle_timeout = 20ms});
  for (int i = 0; i < 5; ++i) pool.Enqueue(blocker.Task());
  ASSERT_TRUE(Eventually([&] { return pool.busy() == 5; }));
  EXPECT_EQ(pool.threads(), 5u);
  blocker.Release();
  EXPECT_TRUE(Eventually([&] { return pool.threads() == 1; })) << pool.threads();
  // The one kept still serves.
  std::atomic<bool> ran{false};
  pool.Enqueue([&ran] { ran = true; });
  EXPECT_TRUE(Eventually([&] { return ran.load(); }));
}

}  // namespace
}  // namespace kenning
