#include "reasoning/visual_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace kenning::reasoning {
namespace {

// Two environments that never mix: every image's nearest others are its own
// environment's, so the leave-one-out share of the own environment rises
// towards 1 as the width shrinks; the best width is the grid's smallest, S/20.
TEST(FitShareWidthTest, SeparatedEnvironmentsGetTheNarrowestWidth) {
  search::Matrix images = (search::Matrix(4, 2) << 0, 0, 0, 1, 3, 0, 3, 1).finished();
  EXPECT_NEAR(FitShareWidth(images, {0, 0, 1, 1}, 1.0), 1.0 / 20, 1e-12);
}

// Interleaved environments on a line (A at 0 and 2, B at 1 and 3): every
// image's nearest other belongs to the other environment, so a narrow width
// gives its own environment almost no share; the widest width (2 S) is best.
TEST(FitShareWidthTest, InterleavedEnvironmentsGetTheWidestWidth) {
  search::Matrix images = (search::Matrix(4, 1) << 0, 2, 1, 3).finished();
  const double w = FitShareWidth(images, {0, 0, 1, 1}, 1.0);
  EXPECT_GT(w, 1.8);
  EXPECT_LE(w, 2.0);
}

// With fit_share_width the expert share's width is fitted; CA-zero's
// neighbourhood keeps S*.
TEST(FitShareWidthTest, FittingChangesOnlyTheExpertShare) {
  std::vector<EnvironmentImages> envs = {
      {"a", (search::Matrix(2, 2) << 0, 0, 0, 1).finished(), ""},
      {"b", (search::Matrix(2, 2) << 3, 0, 3, 1).finished(), ""}};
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

// The overlap_k nearest images with ties at the k-th distance: the lower
// indices (the reference set's order) win. Six images at the frame's own
// point (three of a, then three of b) and one of c far away; the four
// nearest are a's three and b's first, equally weighted: 3/4, 1/4, 0.
TEST(NeighbourhoodTest, TiesAtTheKthImageGoToTheLowerIndices) {
  std::vector<EnvironmentImages> envs = {
      {"a", (search::Matrix(3, 2) << 1, 1, 1, 1, 1, 1).finished(), ""},
      {"b", (search::Matrix(3, 2) << 1, 1, 1, 1, 1, 1).finished(), ""},
      {"c", (search::Matrix(1, 2) << 6, 1).finished(), ""}};
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;
  m.overlap_k = 4;
  auto space = VisualSpace::Build(envs, m, 1.0, 1.0);
  ASSERT_TRUE(space.ok()) << space.status().ToString();
  const std::vector<double> v = space->Neighbourhood((search::Vector(2) << 1, 1).finished());
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[0], 0.75);
  EXPECT_DOUBLE_EQ(v[1], 0.25);
  EXPECT_DOUBLE_EQ(v[2], 0.0);
}

// Environments of images around their own centre in `rank` random
// directions of a `dim`-d space (plus isotropic noise of sd `noise`).
std::vector<EnvironmentImages> LowRankEnvironments(int environments, int per_environment, int dim,
                                                   int rank, float noise) {
  std::mt19937 rng(5);
  std::normal_distribution<float> normal;
  search::Matrix basis(rank, dim);
  for (int i = 0; i < rank; ++i) {
    for (int j = 0; j < dim; ++j) basis(i, j) = normal(rng) / std::sqrt(static_cast<float>(dim));
  }
  std::vector<EnvironmentImages> envs;
  for (int e = 0; e < environments; ++e) {
    search::Vector centre(rank);
    for (int i = 0; i < rank; ++i) centre[i] = 3 * normal(rng);
    EnvironmentImages env;
    env.name = "env" + std::to_string(e);
    env.embeddings.resize(per_environment, dim);
    for (int n = 0; n < per_environment; ++n) {
      search::Vector z = centre;
      for (int i = 0; i < rank; ++i) z[i] += normal(rng);
      env.embeddings.row(n) = z.transpose() * basis;
      for (int j = 0; j < dim; ++j) env.embeddings(n, j) += noise * normal(rng);
    }
    envs.push_back(std::move(env));
  }
  return envs;
}

MethodConfig RawDefault(int components) {
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;
  m.reference_scan.components = components;
  m.reference_scan.rescore = 30;
  return m;
}

void ExpectNear(const std::vector<double>& a, const std::vector<double>& b, double tolerance,
                const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t e = 0; e < a.size(); ++e) EXPECT_NEAR(a[e], b[e], tolerance) << what << " " << e;
}

// The three shares of frame `g` in both spaces, within `tolerance`; the
// first space's neighbourhood.
std::vector<double> ExpectSameShares(const VisualSpace& sketched, const VisualSpace& exact,
                                     const search::Vector& g, double tolerance,
                                     const std::string& frame) {
  const auto a = sketched.Distribute(g, true), b = exact.Distribute(g, true);
  ExpectNear(a.relatedness, b.relatedness, tolerance, frame + " relatedness");
  ExpectNear(a.membership, b.membership, tolerance, frame + " membership");
  ExpectNear(a.neighbourhood, b.neighbourhood, tolerance, frame + " neighbourhood");
  return a.neighbourhood;
}

// The same environments with `components` and with every distance exact.
struct SpacePair {
  VisualSpace sketched, exact;
};
SpacePair SketchedAndExact(const std::vector<EnvironmentImages>& envs, int components) {
  auto sketched = VisualSpace::Build(envs, RawDefault(components), 4.0, 1.0);
  auto exact = VisualSpace::Build(envs, RawDefault(0), 4.0, 1.0);
  if (!sketched.ok() || !exact.ok()) {
    ADD_FAILURE() << "the spaces did not build";
    return {};
  }
  EXPECT_EQ(sketched->sketch_components(), components);
  EXPECT_EQ(exact->sketch_components(), 0);
  return {*sketched, *exact};
}

// References inside the components' span: y − μ = Pᵀ P (y − μ), so the
// estimate's dropped cross term (x − μ)·(I − PᵀP)(y − μ) is 0 for every
// frame x and the sketch's distances, and with them all three shares, are
// those of the exact scan, on frames in the span and off it.
TEST(ReferenceSketchTest, ReferencesInsideItsComponentsGiveTheExactShares) {
  const SpacePair spaces = SketchedAndExact(LowRankEnvironments(3, 60, 96, 5, 0), 8);
  ASSERT_FALSE(HasFailure());
  const VisualSpace* sketched = &spaces.sketched;
  const VisualSpace* exact = &spaces.exact;
  std::mt19937 rng(9);
  std::normal_distribution<float> normal;
  for (int f = 0; f < 6; ++f) {
    search::Vector g = sketched->images().row(f * 29).transpose();
    if (f % 2 == 1) {
      for (int j = 0; j < g.size(); ++j) g[j] += 0.3f * normal(rng);  // off the span
    }
    ExpectSameShares(*sketched, *exact, g, 1e-4, "frame " + std::to_string(f));
  }
}

// References with noise in every direction: the components leave a part
// out, the far images' distances are estimates, and the nearest 30 (which
// hold the 20 nearest of the neighbourhood) are exact. The shares stay
// within 0.01 of the exact scan's; the bulk path gives the per-frame shares.
TEST(ReferenceSketchTest, NoisyReferencesGiveNearlyTheExactShares) {
  const SpacePair spaces = SketchedAndExact(LowRankEnvironments(4, 60, 128, 6, 0.15f), 16);
  ASSERT_FALSE(HasFailure());
  const VisualSpace* sketched = &spaces.sketched;
  const VisualSpace* exact = &spaces.exact;
  std::mt19937 rng(3);
  std::normal_distribution<float> normal;
  search::Matrix frames(8, 128);
  for (int f = 0; f < frames.rows(); ++f) {
    frames.row(f) = sketched->images().row(f * 31);
    for (int j = 0; j < frames.cols(); ++j) frames(f, j) += 0.1f * normal(rng);
  }
  const auto bulk = sketched->Neighbourhoods(frames);
  ASSERT_EQ(bulk.size(), 8u);
  for (int f = 0; f < frames.rows(); ++f) {
    const search::Vector g = frames.row(f).transpose();
    const std::string frame = "frame " + std::to_string(f);
    const auto neighbourhood = ExpectSameShares(*sketched, *exact, g, 0.01, frame);
    ExpectNear(bulk[static_cast<size_t>(f)], neighbourhood, 1e-4, frame + " bulk");
  }
}

// Too few references for the sketch to pay (4 × rescore or fewer), too few
// dimensions (2 × components or fewer), or a method that never scans them:
// every distance exact.
TEST(ReferenceSketchTest, SmallSpacesScanExactly) {
  auto few = VisualSpace::Build(LowRankEnvironments(2, 60, 96, 5, 0.1f), RawDefault(8), 4, 1);
  auto narrow = VisualSpace::Build(LowRankEnvironments(3, 60, 16, 5, 0.1f), RawDefault(8), 4, 1);
  MethodConfig paper = PaperMethod();
  auto prototypes = VisualSpace::Build(LowRankEnvironments(3, 60, 96, 5, 0.1f), paper, 4, 1);
  ASSERT_TRUE(few.ok() && narrow.ok() && prototypes.ok());
  EXPECT_EQ(few->sketch_components(), 0);     // 120 ≤ 4 × 30
  EXPECT_EQ(narrow->sketch_components(), 0);  // 16 ≤ 2 × 8
  EXPECT_EQ(prototypes->sketch_components(), 0);
}

}  // namespace
}  // namespace kenning::reasoning

namespace kenning::reasoning {
namespace {

// References at (0, 0) and (3, 0), S = 1, unit scale. A frame at (0.5, 0)
// has kernel exp(−0.25) ≈ 0.78 to its nearest reference, one at (0, 1.2)
// exp(−1.44) ≈ 0.24: with overlap_min_coverage 0.5 only the first gets a
// neighbourhood. A frame at (1.5, 0), halfway, has shares 1/2, 1/2: with
// overlap_min_peak 0.6 it is diffuse and gets none either.
TEST(NeighbourhoodTest, FramesTheReferencesDoNotCoverGetNone) {
  std::vector<EnvironmentImages> envs = {{"a", (search::Matrix(1, 2) << 0, 0).finished(), ""},
                                         {"b", (search::Matrix(1, 2) << 3, 0).finished(), ""}};
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;
  m.sharp_overlap = false;
  m.overlap_min_coverage = 0.5;
  auto space = VisualSpace::Build(envs, m, 1.0, 1.0);
  ASSERT_TRUE(space.ok()) << space.status().ToString();
  auto sum = [](const std::vector<double>& v) { return v[0] + v[1]; };
  EXPECT_NEAR(sum(space->Neighbourhood((search::Vector(2) << 0.5, 0).finished())), 1.0, 1e-9);
  EXPECT_EQ(sum(space->Neighbourhood((search::Vector(2) << 0, 1.2).finished())), 0.0);
  EXPECT_EQ(sum(space->Distribute((search::Vector(2) << 0, 1.2).finished(), true).neighbourhood),
            0.0);
  // The expert's relatedness is not gated.
  EXPECT_NEAR(sum(space->Distribute((search::Vector(2) << 0, 1.2).finished(), true).relatedness),
              1.0, 1e-9);
  m.overlap_min_coverage = 0;
  m.overlap_min_peak = 0.6;
  auto peaked = VisualSpace::Build(envs, m, 1.0, 1.0);
  ASSERT_TRUE(peaked.ok());
  EXPECT_EQ(sum(peaked->Neighbourhood((search::Vector(2) << 1.5, 0).finished())), 0.0);
  EXPECT_NEAR(sum(peaked->Neighbourhood((search::Vector(2) << 0.5, 0).finished())), 1.0, 1e-9);
}

}  // namespace
}  // namespace kenning::reasoning
