#include "base/fifo_gate.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

namespace kenning {
namespace {

void WaitUntilQueued(const FifoGate& gate, size_t n) {
  while (gate.waiting() < n) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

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
      WaitUntilQueued(gate, static_cast<size_t>(id));
    }
  }
  threads.emplace_back(visitor(4));
  for (auto& t : threads) t.join();
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(gate.waiting(), 0u);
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
  EXPECT_EQ(most.load(), 2);
  EXPECT_EQ(entries.load(), 1600);
}

// A gate asked for no slots still admits one holder at a time.
TEST(FifoGateTest, HasAtLeastOneSlot) { EXPECT_EQ(FifoGate(0).slots(), 1u); }

}  // namespace
}  // namespace kenning
