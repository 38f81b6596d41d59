#include "base/fifo_gate.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <latch>
#include <mutex>
#include <thread>
#include <vector>

namespace kenning {
namespace {

// Waits until `condition` holds; false after 30 s (a broken gate fails the
// test instead of hanging it). Polls the real state: no fixed wait.
bool WaitFor(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

// A thread that takes a pass, says so, and holds it until Leave().
class Holder {
 public:
  explicit Holder(FifoGate& gate)
      : thread_([this, &gate] {
          FifoGate::Pass pass(gate);
          inside_ = true;
          leave_.wait();
        }) {}
  ~Holder() {
    Leave();
    thread_.join();
  }
  bool inside() const { return inside_; }
  void Leave() {
    if (!left_.exchange(true)) leave_.count_down();
  }

 private:
  std::atomic<bool> inside_{false}, left_{false};
  std::latch leave_{1};
  std::thread thread_;  // last: starts after the members it uses
};

// One slot, held; three threads queue one after another; a fourth arrives
// after the slot is freed but while the queue is still full. They get in in
// the order they queued, and the latecomer last.
TEST(FifoGateTest, AdmitsWaitersInArrivalOrder) {
  FifoGate gate(1);
  std::mutex mu;
  std::vector<int> order;
  std::vector<std::thread> threads;
  auto visitor = [&](int id) {
    return [&, id] {
      FifoGate::Pass pass(gate);
      std::lock_guard<std::mutex> lock(mu);
      order.push_back(id);
    };
  };
  {
    FifoGate::Pass held(gate);
    for (int id = 1; id <= 3; ++id) {
      threads.emplace_back(visitor(id));
      EXPECT_TRUE(WaitFor([&] { return gate.waiting() == static_cast<size_t>(id); }))
          << "visitor " << id << " did not queue";
    }
  }
  threads.emplace_back(visitor(4));
  for (auto& t : threads) t.join();
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(gate.waiting(), 0u);
}

// Two slots: two holders are inside at once; a third queues and stays out
// until one of them leaves, then gets in.
TEST(FifoGateTest, AdmitsAsManyHoldersAsSlotsAndQueuesTheNext) {
  FifoGate gate(2);
  Holder first(gate), second(gate);
  EXPECT_TRUE(WaitFor([&] { return first.inside() && second.inside(); }))
      << "two slots did not admit two holders at once";
  Holder third(gate);
  EXPECT_TRUE(WaitFor([&] { return gate.waiting() == 1 || third.inside(); }));
  EXPECT_FALSE(third.inside()) << "a third holder got in while both slots were held";
  EXPECT_EQ(gate.waiting(), 1u);
  first.Leave();  // its slot goes to the third
  EXPECT_TRUE(WaitFor([&] { return third.inside(); })) << "the freed slot was not passed on";
  EXPECT_EQ(gate.waiting(), 0u);
  EXPECT_TRUE(second.inside());
  // All told to leave before any is joined, so a broken gate ends the test too.
  second.Leave();
  third.Leave();
}

// Eight threads entering 200 times each through two slots: never more than
// two inside at once, and every entry gets through.
TEST(FifoGateTest, NeverAdmitsMoreThanItsSlots) {
  FifoGate gate(2);
  std::atomic<int> inside{0}, most{0}, entries{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 200; ++i) {
        FifoGate::Pass pass(gate);
        const int now = ++inside;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
        std::this_thread::yield();
        --inside;
        ++entries;
      }
    });
  }
  for (auto& t : threads) t.join();
  // How many were inside at once depends on the scheduler; that two can be
  // is AdmitsAsManyHoldersAsSlotsAndQueuesTheNext's part.
  EXPECT_LE(most.load(), 2);
  EXPECT_GE(most.load(), 1);
  EXPECT_EQ(entries.load(), 1600);
}

// A gate asked for no slots still admits one holder at a time.
TEST(FifoGateTest, HasAtLeastOneSlot) { EXPECT_EQ(FifoGate(0).slots(), 1u); }

}  // namespace
}  // namespace kenning
