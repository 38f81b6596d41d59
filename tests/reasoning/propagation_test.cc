#include "reasoning/propagation.h"

#include <gtest/gtest.h>

namespace kenning::reasoning {
namespace {

search::Vector P(float x) { return (search::Vector(1) << x).finished(); }

TEST(PropagationTest, BetweenTwoAnswersEachFrameTakesTheNearerEndpoint) {
  // A drive from a competent place at 0 to an incompetent one at 10.
  std::vector<search::Vector> frames = {P(1), P(4), P(4.9), P(5), P(6), P(9.5)};
  auto labels = Propagate(frames, Endpoint{P(0), true}, Endpoint{P(10), false}, 1.0, 0.5);
  ASSERT_EQ(labels.size(), 6u);
  EXPECT_EQ(labels[0], true);
  EXPECT_EQ(labels[1], true);
  EXPECT_EQ(labels[2], true);
  EXPECT_EQ(labels[3], false);  // exactly halfway: the newer answer
  EXPECT_EQ(labels[4], false);
  EXPECT_EQ(labels[5], false);
}

TEST(PropagationTest, WithoutAPreviousEndpointOnlyFramesTheAnswerKnowsAreLabelled) {
  // S = 1, threshold 0.5: labelled when d² ≤ ln 2 ≈ 0.693, i.e. d ≤ 0.83.
  auto labels = Propagate({P(9.5), P(9), P(5)}, std::nullopt, Endpoint{P(10), false}, 1.0, 0.5);
  EXPECT_EQ(labels[0], false);
  EXPECT_EQ(labels[1], std::nullopt);  // d = 1: exp(−1) = 0.37 < 0.5
  EXPECT_EQ(labels[2], std::nullopt);
}

}  // namespace
}  // namespace kenning::reasoning
