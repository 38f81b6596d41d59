#include "reasoning/visual_space.h"

#include <gtest/gtest.h>

namespace kenning {
namespace {

// Two environments that never mix: every image's nearest others are its own
// environment's, so the leave-one-out share of the own environment rises
// towards 1 as the width shrinks; the best width is the grid's smallest, S/20.
TEST(FitShareWidthTest, SeparatedEnvironmentsGetTheNarrowestWidth) {
  Matrix images = (Matrix(4, 2) << 0, 0, 0, 1, 3, 0, 3, 1).finished();
  EXPECT_NEAR(FitShareWidth(images, {0, 0, 1, 1}, 1.0), 1.0 / 20, 1e-12);
}

// Interleaved environments on a line (A at 0 and 2, B at 1 and 3): every
// image's nearest other belongs to the other environment, so a narrow width
// gives its own environment almost no share; the widest width (2 S) is best.
TEST(FitShareWidthTest, InterleavedEnvironmentsGetTheWidestWidth) {
  Matrix images = (Matrix(4, 1) << 0, 2, 1, 3).finished();
  const double w = FitShareWidth(images, {0, 0, 1, 1}, 1.0);
  EXPECT_GT(w, 1.8);
  EXPECT_LE(w, 2.0);
}

// With fit_share_width the expert share's width is fitted; CA-zero's
// neighbourhood keeps S*.
TEST(FitShareWidthTest, FittingChangesOnlyTheExpertShare) {
  std::vector<EnvironmentImages> envs = {{"a", (Matrix(2, 2) << 0, 0, 0, 1).finished(), ""},
                                         {"b", (Matrix(2, 2) << 3, 0, 3, 1).finished(), ""}};
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;
  m.fit_share_width = true;
  auto space = VisualSpace::Build(envs, m, 1.0, 1.0);
  ASSERT_TRUE(space.ok()) << space.status().ToString();
  EXPECT_NEAR(space->share_width(), 1.0 / 20, 1e-12);
  EXPECT_EQ(space->kernel_width(), 1.0);
  m.fit_share_width = false;
  auto fixed = VisualSpace::Build(envs, m, 1.0, 1.0);
  ASSERT_TRUE(fixed.ok());
  EXPECT_EQ(fixed->share_width(), 1.0);
}

}  // namespace
}  // namespace kenning
