#include "reasoning/memory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <thread>

namespace kenning::reasoning {
namespace {

constexpr int kDim = 64, kEnvironments = 4;

// Clustered random data: four environments of 50 reference images each.
class MemoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::normal_distribution<float> normal;
    for (int e = 0; e < kEnvironments; ++e) {
      search::Vector c(kDim);
      for (int j = 0; j < kDim; ++j) c[j] = 3 * normal(rng_);
      centres_.push_back(c);
      EnvironmentImages env;
      env.name = "env" + std::to_string(e);
      env.embeddings.resize(50, kDim);
      for (int i = 0; i < 50; ++i) env.embeddings.row(i) = Around(e).transpose();
      envs_.push_back(std::move(env));
    }
    method_ = DefaultMethod();
    method_.overlap_k = 10;
  }
  search::Vector Around(int e) {
    std::normal_distribution<float> normal;
    search::Vector v = centres_[static_cast<size_t>(e)];
    for (int j = 0; j < kDim; ++j) v[j] += normal(rng_);
    return v;
  }
  VisualSpace Space(const MethodConfig& m) {
    auto cal = CalibrateSpace(envs_, m);
    EXPECT_TRUE(cal.ok());
    return *VisualSpace::Build(envs_, m, cal->scale, cal->kernel_width);
  }
  std::vector<Experience> Items(int n) {
    std::vector<Experience> items;
    for (int i = 0; i < n; ++i)
      items.push_back({i, i % 2 == 0, ExperienceSource::kHuman, Around(i % kEnvironments)});
    return items;
  }

  //! The bounded search finds what the full scan finds, for the k of
  //! CA-zero's nearest memory and of the calibration's 16 neighbours.
  static void ExpectNearestExact(const Memory& memory, const search::Vector& g) {
    std::vector<Memory::Match> fast, full;
    for (int k : {1, 5, 16}) {
      memory.Nearest(g, k, &fast);
      memory.NearestExact(g, k, &full);
      ASSERT_EQ(fast.size(), full.size());
      for (size_t i = 0; i < fast.size(); ++i) {
        EXPECT_EQ(fast[i].index, full[i].index);
        EXPECT_EQ(fast[i].squared_distance, full[i].squared_distance);
        EXPECT_EQ(fast[i].squared_distance, memory.SquaredDistance(g, fast[i].index));
      }
    }
  }

  std::mt19937 rng_{3};
  std::vector<search::Vector> centres_;
  std::vector<EnvironmentImages> envs_;
  MethodConfig method_;
};

TEST_F(MemoryTest, BoundedSearchEqualsFullScan) {
  VisualSpace space = Space(method_);
  auto memory = Memory::Build(space, Items(3000));
  ASSERT_TRUE(memory.ok());
  for (int q = 0; q < 50; ++q)
    ExpectNearestExact(*memory, space.Features(Around(q % kEnvironments)));
}

// Reference images spread most along a few directions besides their
// environments' centres, as real embeddings are: 16 of the 64 dimensions
// with 6 times the spread. The span of the 4 prototypes (3 dimensions)
// leaves out nearly all of that spread (16 × 36 of 16 × 36 + 48), and 32
// main directions (half the dimensions) take in the 16 strong ones, far
// more than half of it: the bound keeps both, 3 + 32 dimensions, and the
// search stays exact.
TEST_F(MemoryTest, BoundsAlongTheMainDirectionsKeepTheSearchExact) {
  std::normal_distribution<float> normal;
  for (int e = 0; e < kEnvironments; ++e) {
    for (int i = 0; i < 50; ++i) {
      for (int j = 0; j < 16; ++j) envs_[e].embeddings(i, j) = centres_[e][j] + 6 * normal(rng_);
    }
  }
  VisualSpace space = Space(method_);
  ASSERT_NE(space.projection(), nullptr);
  EXPECT_EQ(space.projection()->dim(), 3 + 32);
  std::vector<Experience> items = Items(2000);
  for (Experience& x : items) {
    for (int j = 0; j < 16; ++j) x.raw[j] += 5 * normal(rng_);
  }
  auto memory = Memory::Build(space, items);
  ASSERT_TRUE(memory.ok());
  for (int q = 0; q < 40; ++q) {
    search::Vector g = space.Features(items[static_cast<size_t>(q * 37)].raw);
    for (int j = 0; j < kDim; ++j) g[j] += 0.01f * normal(rng_);
    ExpectNearestExact(*memory, g);
  }
}

// A robot standing still: hundreds of identical experiences, which no
// distance bound can tell apart, searched from several threads at once.
// Identical rows are equally near, so the k nearest are the k lowest indices
// of the copies.
TEST_F(MemoryTest, StandingStillSearchedConcurrentlyFindsTheFirstCopies) {
  VisualSpace space = Space(method_);
  std::vector<Experience> items = Items(100);
  const search::Vector still = Around(2);
  for (int i = 100; i < 600; ++i) items.push_back({i, true, ExperienceSource::kPropagated, still});
  auto memory = Memory::Build(space, items);
  ASSERT_TRUE(memory.ok());
  const search::Vector g = space.Features(still);
  const search::Vector other = space.Features(Around(1));
  std::vector<Memory::Match> expected_other;
  memory->NearestExact(other, 3, &expected_other);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      std::vector<Memory::Match> m;
      for (int round = 0; round < 50; ++round) {
        memory->Nearest(g, 3, &m);
        bool ok = m.size() == 3;
        for (size_t i = 0; ok && i < 3; ++i) {
          ok =
              m[i].index == 100 + i && m[i].squared_distance == memory->SquaredDistance(g, 100 + i);
        }
        memory->Nearest(other, 3, &m);
        for (size_t i = 0; ok && i < 3; ++i) {
          ok = m[i].index == expected_other[i].index &&
               m[i].squared_distance == expected_other[i].squared_distance;
        }
        if (!ok) ++wrong;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
}

// Runs of copies are skipped past their first k rows, so a run must end at
// the first row that differs, and a copy after it starts a run of its own:
// after n distinct rows, rows n … n+4 and n+6 … n+8 hold one frame x, row
// n+5 another frame y. Both scans skip copies: the bounded one (600 rows
// before the copies) and the full one of a small memory (20).
TEST_F(MemoryTest, ARunOfCopiesEndsAtTheFirstDifferentRow) {
  VisualSpace space = Space(method_);
  for (const size_t n : {size_t{600}, size_t{20}}) {
    SCOPED_TRACE(n);
    std::vector<Experience> items = Items(static_cast<int>(n));
    const search::Vector x = Around(2), y = Around(3);
    for (size_t i = n; i < n + 9; ++i) {
      items.push_back(
          {static_cast<int64_t>(i), true, ExperienceSource::kPropagated, i == n + 5 ? y : x});
    }
    auto memory = Memory::Build(space, items);
    ASSERT_TRUE(memory.ok());
    auto nearest = [&](const Memory& m, const search::Vector& g, int k) {
      std::vector<Memory::Match> matches;
      m.Nearest(g, k, &matches);
      std::vector<int64_t> indices;  // from the first copy
      for (const Memory::Match& match : matches)
        indices.push_back(static_cast<int64_t>(match.index) - static_cast<int64_t>(n));
      return indices;
    };
    const search::Vector gx = space.Features(x), gy = space.Features(y);
    EXPECT_EQ(nearest(*memory, gy, 1), (std::vector<int64_t>{5}));
    EXPECT_EQ(nearest(*memory, gx, 6), (std::vector<int64_t>{0, 1, 2, 3, 4, 6}));

    // A branch (an append to an older memory) continues its own rows: after
    // the copies n … n+2 its y at n+3 and x at n+4; the tip has x at n+3 … n+5.
    Memory base =
        *Memory::Build(space, std::vector<Experience>(items.begin(), items.begin() + n + 3));
    Memory tip = *base.With(space, {items[n + 6], items[n + 7], items[n + 8]});
    Memory branch = *base.With(space, {items[n + 5], items[n + 6]});
    EXPECT_EQ(nearest(tip, gx, 5), (std::vector<int64_t>{0, 1, 2, 3, 4}));
    EXPECT_EQ(nearest(branch, gx, 4), (std::vector<int64_t>{0, 1, 2, 4}));
    EXPECT_EQ(nearest(branch, gy, 1), (std::vector<int64_t>{3}));
  }
}

// x rounded to the nearest IEEE half (11 significant bits, ties to even;
// below 2^-14 the fixed quantum 2^-24 of the subnormals).
double RoundedToHalf(double x) {
  int e = 0;
  std::frexp(x, &e);  // |x| = m · 2^e, 0.5 ≤ m < 1
  const double quantum = std::ldexp(1.0, std::max(e, -13) - 11);
  return std::nearbyint(x / quantum) * quantum;
}

// An experience's features are stored rounded to half: the distance of a
// frame to it is the distance to the rounded row. The frame is moved off the
// row by 0.02 per coordinate, away from where rounding moved each one, so
// the rounding adds 2 · 0.02 · Σ|h_j − r_j| to d², far above float error.
TEST_F(MemoryTest, RowsAreKeptAtHalfPrecision) {
  VisualSpace space = Space(method_);
  const Experience e{7, true, ExperienceSource::kHuman, Around(3)};
  Memory memory = *Memory::Build(space, {e});
  const search::Vector h = space.Features(e.raw);
  search::Vector g = h;
  double rounded = 0, unrounded = 0, moved = 0;
  for (int j = 0; j < kDim; ++j) {
    const double r = RoundedToHalf(h[j]);
    g[j] = static_cast<float>(h[j] + (r <= h[j] ? 0.02 : -0.02));
    rounded += (g[j] - r) * (g[j] - r);
    unrounded += (g[j] - static_cast<double>(h[j])) * (g[j] - static_cast<double>(h[j]));
    moved += 2 * 0.02 * std::abs(h[j] - r);
  }
  ASSERT_GT(moved, 1e-5);
  EXPECT_NEAR(memory.SquaredDistance(g, 0), rounded, 1e-6);
  EXPECT_GT(std::abs(memory.SquaredDistance(g, 0) - unrounded), moved / 2);
  std::vector<Memory::Match> m;
  memory.Nearest(g, 1, &m);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].squared_distance, rounded, 1e-6);
}

TEST_F(MemoryTest, AppendingKeepsOlderMemoriesAsTheyWere) {
  VisualSpace space = Space(method_);
  Memory base = *Memory::Build(space, Items(20));
  Experience e{100, true, ExperienceSource::kHuman, Around(0)};
  search::Vector g = space.Features(e.raw);
  Memory tip = base.WithFeatures(space, e, g, space.Neighbourhood(g));
  // A second append to the old memory (a branch) must not disturb the first.
  Experience other{200, false, ExperienceSource::kHuman, Around(1)};
  search::Vector h = space.Features(other.raw);
  Memory branch = base.WithFeatures(space, other, h, space.Neighbourhood(h));
  EXPECT_EQ(base.size(), 20u);
  ASSERT_EQ(tip.size(), 21u);
  ASSERT_EQ(branch.size(), 21u);
  EXPECT_EQ(tip.entry(20).id, 100);
  EXPECT_EQ(branch.entry(20).id, 200);
  // Row 20 holds each one's own frame (up to its rounding to half: ~1e-7
  // here, where other rows lie ~1 away).
  EXPECT_LT(tip.SquaredDistance(g, 20), 1e-5f);
  EXPECT_LT(branch.SquaredDistance(h, 20), 1e-5f);
  std::vector<Memory::Match> m;
  base.Nearest(g, 1, &m);
  EXPECT_LT(m[0].index, 20u);
}

TEST_F(MemoryTest, LargeMemoriesUseTheGraphWithAnExactTail) {
  MethodConfig m = method_;
  m.memory_index.approximate_above = 1000;
  m.memory_index.tail_limit = 100;
  // Built on one thread the graph is the same every run (a threaded build
  // inserts in a racy order), so the recall below is too.
  m.memory_index.build_threads = 1;
  VisualSpace space = Space(m);
  Memory built = *Memory::Build(space, Items(1500));
  // Adding never builds the graphs; Indexed does.
  EXPECT_FALSE(built.approximate());
  EXPECT_TRUE(built.NeedsIndex(space));
  Memory memory = *built.Indexed(space);
  EXPECT_TRUE(memory.approximate());
  EXPECT_EQ(memory.indexed_rows(), 1500u);
  EXPECT_FALSE(memory.NeedsIndex(space));
  Memory more = *memory.With(space, Items(50));
  EXPECT_TRUE(more.approximate());
  EXPECT_EQ(more.indexed_rows(), 1500u);
  EXPECT_FALSE(more.NeedsIndex(space));  // a tail of 50 ≤ 100
  EXPECT_TRUE(more.With(space, Items(51))->NeedsIndex(space));
  std::vector<Memory::Match> found, exact;
  int hits = 0;
  for (int q = 0; q < 100; ++q) {
    search::Vector g = space.Features(Around(q % kEnvironments));
    more.Nearest(g, 1, &found);
    more.NearestExact(g, 1, &exact);
    hits += found[0].index == exact[0].index;
  }
  EXPECT_GE(hits, 95);
  // A frame identical to an experience of the tail is found exactly.
  Experience last = Items(1)[0];
  last.id = 999;
  search::Vector g = space.Features(last.raw);
  Memory tail = more.WithFeatures(space, last, g, space.Neighbourhood(g));
  tail.Nearest(g, 1, &found);
  EXPECT_EQ(tail.entry(found[0].index).id, 999);
  std::vector<float> sqrt_v;
  for (double x : space.Neighbourhood(g)) sqrt_v.push_back(static_cast<float>(std::sqrt(x)));
  EXPECT_NEAR(tail.BestOverlap(sqrt_v.data()).coefficient, 1.0f, 1e-5);
}

TEST_F(MemoryTest, GrownMemoriesAdoptTheGraphsOfAnEarlierState) {
  MethodConfig m = method_;
  m.memory_index.approximate_above = 100;
  m.memory_index.tail_limit = 10;
  m.memory_index.build_threads = 1;  // the same graphs every run
  VisualSpace space = Space(m);
  const std::vector<Experience> first = Items(200), second = Items(30);
  Memory base = *Memory::Build(space, first);
  Memory tip = *base.With(space, second);  // grows while `base` is indexed
  Memory indexed = *base.Indexed(space);
  Memory adopted = tip.WithGraphsOf(indexed);
  EXPECT_EQ(adopted.size(), 230u);
  EXPECT_EQ(adopted.indexed_rows(), 200u);
  EXPECT_TRUE(adopted.NeedsIndex(space));  // 30 rows outside the graphs > 10
  // Rows in the graphs and rows after them are both found.
  std::vector<Memory::Match> found;
  for (auto [e, row] : {std::pair{&first[5], 5u}, {&second[15], 215u}, {&second[29], 229u}}) {
    adopted.Nearest(space.Features(e->raw), 1, &found);
    EXPECT_EQ(found[0].index, row);
    EXPECT_EQ(found[0].squared_distance, 0.0f);
  }
  // An unrelated memory of the same size never adopts them, nor does a
  // memory whose own graphs cover more rows.
  Memory other = *Memory::Build(space, Items(230));
  EXPECT_EQ(other.WithGraphsOf(indexed).indexed_rows(), 0u);
  Memory reindexed = *adopted.Indexed(space);
  EXPECT_EQ(reindexed.WithGraphsOf(indexed).indexed_rows(), 230u);
  // A branch: another append to `base` after `tip`'s continues on a copy of
  // the shared chunk, so graphs built over the branch do not fit `tip`.
  Memory branch = *base.With(space, Items(30));
  Memory branch_indexed = *branch.Indexed(space);
  EXPECT_EQ(tip.WithGraphsOf(branch_indexed).indexed_rows(), 0u);
  // Cancelled before it starts: Unavailable.
  std::atomic<bool> cancel{true};
  EXPECT_EQ(tip.Indexed(space, &cancel).status().code(), StatusCode::kUnavailable);
}

}  // namespace
}  // namespace kenning::reasoning
