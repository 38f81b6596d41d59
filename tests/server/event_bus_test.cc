#include "server/event_bus.h"

#include <gtest/gtest.h>

namespace kenning::server {
namespace {

Event E(uint64_t seq, std::string type, std::string robot) {
  return {seq, std::move(type), "{}", std::move(robot)};
}

std::vector<uint64_t> Seqs(const std::vector<Event>& events) {
  std::vector<uint64_t> out;
  for (const Event& e : events) out.push_back(e.seq);
  return out;
}

// r1 assessed at 1, 3, 6 and r2 at 2, 5: the latest of each robot stays (6
// and 5), every other kind of event stays, the order is kept.
TEST(EventBusTest, AStreamSendsEachRobotsLatestAssessmentAndEveryOtherEvent) {
  std::vector<Event> events = {E(1, "assessment", "r1"),      E(2, "assessment", "r2"),
                               E(3, "assessment", "r1"),      E(4, "prompt.raised", "r1"),
                               E(5, "assessment", "r2"),      E(6, "assessment", "r1"),
                               E(7, "statement.changed", ""), E(8, "prompt.raised", "r1")};
  EXPECT_EQ(Seqs(LatestAssessments(events)), (std::vector<uint64_t>{4, 5, 6, 7, 8}));
}

TEST(EventBusTest, NothingIsDroppedWithoutARepeatedRobot) {
  std::vector<Event> events = {E(1, "assessment", "r1"), E(2, "assessment", "r2"),
                               E(3, "prompt.answered", "r1")};
  EXPECT_EQ(Seqs(LatestAssessments(events)), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_TRUE(LatestAssessments({}).empty());
}

}  // namespace
}  // namespace kenning::server
