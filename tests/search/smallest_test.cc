#include "search/smallest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

namespace kenning::search {
namespace {

using Indices = std::vector<Eigen::Index>;

// From the definition: every (value, index) pair sorted, the first k taken,
// then listed by index with those at the k-th value last.
std::pair<float, Indices> BySorting(const std::vector<float>& values, const Indices& candidates,
                                    Eigen::Index k) {
  std::vector<std::pair<float, Eigen::Index>> all;
  for (Eigen::Index i : candidates) all.emplace_back(values[static_cast<size_t>(i)], i);
  std::sort(all.begin(), all.end());
  all.resize(std::min(all.size(), static_cast<size_t>(std::max<Eigen::Index>(k, 0))));
  if (all.empty()) return {0.0f, {}};
  const float kth = all.back().first;
  Indices first, last;
  for (const auto& [v, i] : all) (v == kth ? last : first).push_back(i);
  std::sort(first.begin(), first.end());
  std::sort(last.begin(), last.end());
  first.insert(first.end(), last.begin(), last.end());
  return {kth, first};
}

TEST(SmallestTest, TiesAtTheKthValueGoToTheLowerIndicesAndComeLast) {
  const std::vector<float> v = {3, 1, 2, 1, 0.5f, 2};
  Indices order;
  // 0.5 (4), 1 (1), 1 (3): the k-th value 1 is shared by 1 and 3.
  EXPECT_EQ(Smallest(v.data(), nullptr, 6, 3, &order), 1.0f);
  EXPECT_EQ(order, (Indices{4, 1, 3}));
  // One more: 2 at 2 and 5, the lower index 2 taken.
  EXPECT_EQ(Smallest(v.data(), nullptr, 6, 4, &order), 2.0f);
  EXPECT_EQ(order, (Indices{1, 3, 4, 2}));
  // Over candidates 0, 2, 5: 2 (2), 2 (5).
  const Indices candidates = {0, 2, 5};
  EXPECT_EQ(Smallest(v.data(), candidates.data(), 3, 2, &order), 2.0f);
  EXPECT_EQ(order, (Indices{2, 5}));
  EXPECT_EQ(Smallest(v.data(), nullptr, 6, 0, &order), 0.0f);
  EXPECT_TRUE(order.empty());
  EXPECT_EQ(Smallest(v.data(), nullptr, 6, 9, &order), 3.0f);
  EXPECT_EQ(order, (Indices{1, 2, 3, 4, 5, 0}));
}

// Sizes that take the sampled bound (n ≥ 16 k and ≥ 1024) and that do not,
// values with many ties and without, a few smallest values only at the end
// (where a strided sample sees few of them), the smallest values only where
// the sample looks (so that fewer than k lie below its bound), over all
// indices or a subset.
TEST(SmallestTest, EqualsSortingEverything) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  for (const Eigen::Index n : {1, 7, 64, 1023, 1024, 4485, 20000}) {
    for (int kind = 0; kind < 4; ++kind) {
      std::vector<float> values(static_cast<size_t>(n));
      for (float& x : values) {
        x = kind == 1 ? static_cast<float>(rng() % 10) : 1.0f + uniform(rng);
      }
      if (kind == 2) {
        for (Eigen::Index i = std::max<Eigen::Index>(0, n - 40); i < n; ++i)
          values[static_cast<size_t>(i)] = uniform(rng);
      }
      if (kind == 3) {
        for (float& x : values) x = 2.0f + uniform(rng);
        for (Eigen::Index s = 0; s < 256; ++s)
          values[static_cast<size_t>(s * n / 256)] = uniform(rng);
      }
      Indices all(static_cast<size_t>(n)), some;
      for (Eigen::Index i = 0; i < n; ++i) {
        all[static_cast<size_t>(i)] = i;
        if (i % 3 != 1) some.push_back(i);
      }
      for (const Eigen::Index k : {1, 5, 20, 64, 700}) {
        for (const Indices* candidates : {&all, &some}) {
          SCOPED_TRACE(testing::Message() << "n " << n << " kind " << kind << " k " << k
                                          << (candidates == &all ? " all" : " some"));
          const auto [kth, expected] = BySorting(values, *candidates, k);
          Indices order;
          const float got =
              Smallest(values.data(), candidates == &all ? nullptr : candidates->data(),
                       static_cast<Eigen::Index>(candidates->size()), k, &order);
          EXPECT_EQ(got, kth);
          EXPECT_EQ(order, expected);
        }
      }
    }
  }
}

}  // namespace
}  // namespace kenning::search
