#include "search/knn.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace kenning::search {
namespace {

Matrix RandomMatrix(int rows, int cols, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Matrix m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m(r, c) = normal(rng);
  }
  return m;
}

// Independent reference: every pair by explicit loops in double, sorted by
// (distance, index).
std::vector<std::vector<std::pair<double, int>>> BruteForce(const Matrix& base, const Matrix& q,
                                                            int k, bool exclude_self) {
  std::vector<std::vector<std::pair<double, int>>> out(q.rows());
  for (int i = 0; i < q.rows(); ++i) {
    std::vector<std::pair<double, int>> all;
    for (int j = 0; j < base.rows(); ++j) {
      if (exclude_self && i == j) continue;
      double s = 0;
      for (int c = 0; c < base.cols(); ++c) {
        double diff = static_cast<double>(q(i, c)) - base(j, c);
        s += diff * diff;
      }
      all.emplace_back(s, j);
    }
    std::sort(all.begin(), all.end());
    all.resize(std::min<size_t>(k, all.size()));
    out[i] = all;
  }
  return out;
}

void ExpectSameAsBruteForce(const Matrix& base, const Matrix& queries, int k, bool self) {
  StatusOr<ExactKnnIndex> index = ExactKnnIndex::Create(base);
  ASSERT_TRUE(index.ok());
  KnnOptions options;
  options.k = k;
  options.exclude_self = self;
  StatusOr<KnnResult> r = index->Search(queries, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  auto expected = BruteForce(base, queries, k, self);
  for (int i = 0; i < queries.rows(); ++i) {
    for (int j = 0; j < k; ++j) {
      ASSERT_EQ(r->indices(i, j), expected[i][j].second) << "query " << i << " rank " << j;
      EXPECT_NEAR(r->squared_distances(i, j), expected[i][j].first,
                  1e-5 * expected[i][j].first + 1e-6);
    }
  }
}

TEST(KnnTest, MatchesBruteForceOnRandomData) {
  // 700 queries span several 256-row blocks; 300 base rows.
  ExpectSameAsBruteForce(RandomMatrix(300, 48, 1), RandomMatrix(700, 48, 2), 5, false);
}

TEST(KnnTest, SelfJoinExcludesOwnRowAndMatchesBruteForce) {
  Matrix base = RandomMatrix(600, 32, 3);
  ExpectSameAsBruteForce(base, base, 3, true);
}

TEST(KnnTest, MatchesBruteForceInHighDimension) {
  ExpectSameAsBruteForce(RandomMatrix(400, 1280, 4), RandomMatrix(50, 1280, 5), 1, false);
}

TEST(KnnTest, SingleQueryMatchesBatch) {
  Matrix base = RandomMatrix(500, 64, 6);
  Matrix queries = RandomMatrix(20, 64, 7);
  StatusOr<ExactKnnIndex> index = ExactKnnIndex::Create(base);
  ASSERT_TRUE(index.ok());
  KnnOptions options;
  options.k = 4;
  KnnResult batch = *index->Search(queries, options);
  for (int i = 0; i < 20; ++i) {
    StatusOr<Neighbours> one = index->SearchOne(queries.row(i).transpose(), 4);
    ASSERT_TRUE(one.ok());
    for (int j = 0; j < 4; ++j) EXPECT_EQ(one->indices[j], batch.indices(i, j));
  }
  // Leave-one-out on a base row: the row itself (distance 0) is skipped.
  Neighbours loo = *index->SearchOne(base.row(10).transpose(), 1, 10);
  EXPECT_NE(loo.indices[0], 10);
  Neighbours with = *index->SearchOne(base.row(10).transpose(), 1);
  EXPECT_EQ(with.indices[0], 10);
  EXPECT_EQ(with.squared_distances[0], 0.0f);
}

// Three points on a line at 0, 1, 3: worked by hand.
TEST(KnnTest, HandWorkedLine) {
  Matrix base(3, 1);
  base << 0, 1, 3;
  StatusOr<ExactKnnIndex> index = ExactKnnIndex::Create(base);
  KnnResult r = *index->SearchSelf(2);
  EXPECT_EQ(r.indices(0, 0), 1);  // 0 -> 1 (1), then 3 (9)
  EXPECT_EQ(r.squared_distances(0, 0), 1.0f);
  EXPECT_EQ(r.indices(0, 1), 2);
  EXPECT_EQ(r.squared_distances(0, 1), 9.0f);
  EXPECT_EQ(r.indices(2, 0), 1);  // 3 -> 1 (4)
  EXPECT_EQ(r.squared_distances(2, 0), 4.0f);
}

TEST(KnnTest, FewerCandidatesThanKArePadded) {
  Matrix base(2, 2);
  base << 0, 0, 1, 1;
  KnnResult r = *ExactKnnIndex::Create(base)->SearchSelf(3);
  EXPECT_EQ(r.indices(0, 0), 1);
  EXPECT_EQ(r.indices(0, 1), -1);
  EXPECT_EQ(r.squared_distances(0, 1), std::numeric_limits<float>::infinity());
}

TEST(KnnTest, Errors) {
  EXPECT_EQ(ExactKnnIndex::Create(Matrix(0, 4)).status().code(), StatusCode::kInvalidArgument);
  Matrix nan_base = RandomMatrix(3, 2, 8);
  nan_base(1, 1) = std::numeric_limits<float>::quiet_NaN();
  Status s = ExactKnnIndex::Create(nan_base).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("row 1"), std::string::npos) << s.message();
  ExactKnnIndex index = *ExactKnnIndex::Create(RandomMatrix(5, 3, 9));
  KnnOptions options;
  EXPECT_EQ(index.Search(RandomMatrix(2, 4, 1), options).status().code(),
            StatusCode::kInvalidArgument);
  options.k = 0;
  EXPECT_EQ(index.Search(RandomMatrix(2, 3, 1), options).status().code(),
            StatusCode::kInvalidArgument);
  options.k = 1;
  options.exclude_self = true;
  EXPECT_EQ(index.Search(RandomMatrix(2, 3, 1), options).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(index.SearchOne(Vector::Zero(4), 1).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace kenning::search
