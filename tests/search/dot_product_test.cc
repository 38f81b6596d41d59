#include "search/dot_product.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "search/batched_scan.h"

namespace kenning::search {
namespace {

TEST(DotProductTest, RowsOfABlockMatchSingleDotsBitForBit) {
  std::mt19937 rng(1);
  std::normal_distribution<float> normal;
  for (int cols : {1, 7, 8, 15, 16, 17, 33, 100, 1280}) {
    const int rows = 11;
    std::vector<float> a(static_cast<size_t>(rows * cols)), x(static_cast<size_t>(cols));
    for (auto& v : a) v = normal(rng);
    for (auto& v : x) v = normal(rng);
    std::vector<float> out(rows);
    DotProducts(a.data(), rows, cols, x.data(), out.data());
    double reference_error = 0;
    for (int r = 0; r < rows; ++r) {
      EXPECT_EQ(out[static_cast<size_t>(r)], DotProduct(a.data() + r * cols, x.data(), cols));
      double exact = 0;
      for (int j = 0; j < cols; ++j)
        exact += double(a[static_cast<size_t>(r * cols + j)]) * x[static_cast<size_t>(j)];
      reference_error = std::max(reference_error, std::abs(exact - out[static_cast<size_t>(r)]));
    }
    EXPECT_LT(reference_error, 1e-3) << cols;
    std::vector<float> d2(rows);
    SquaredDistances(a.data(), rows, cols, x.data(), d2.data());
    double exact = 0;
    for (int j = 0; j < cols; ++j) {
      double d = double(a[static_cast<size_t>(j)]) - x[static_cast<size_t>(j)];
      exact += d * d;
    }
    EXPECT_NEAR(d2[0], exact, 1e-3 * exact);
  }
}

TEST(DotProductTest, RunsThePathTheEnvironmentAsksFor) {
  const char* forced = std::getenv("KENNING_ISA");
  const std::string path = DotProductKernels();
  if (forced == nullptr) {
    EXPECT_TRUE(path == "avx512" || path == "avx2" || path == "portable") << path;
  } else if (std::string(forced) == "portable") {
    EXPECT_EQ(path, "portable");
  } else if (std::string(forced) == "avx2" && path != "portable") {  // portable: no AVX2 here
    EXPECT_EQ(path, "avx2");
  }
}

TEST(DotProductTest, ManyQueriesOfASmallMatrixByHand) {
  const std::vector<float> a = {1, 2, 3, 4, 5, 6};  // 3 rows × 2
  const std::vector<float> x1 = {1, 0}, x2 = {0, 1}, x3 = {1, 1};
  std::vector<float> o1(3), o2(3), o3(3);
  const float* xs[] = {x1.data(), x2.data(), x3.data()};
  float* outs[] = {o1.data(), o2.data(), o3.data()};
  DotProductsMany(a.data(), 3, 2, xs, 3, outs);
  EXPECT_EQ(o1, (std::vector<float>{1, 3, 5}));
  EXPECT_EQ(o2, (std::vector<float>{2, 4, 6}));
  EXPECT_EQ(o3, (std::vector<float>{3, 7, 11}));
}

TEST(DotProductTest, ManyQueriesMatchOneQueryScansBitForBit) {
  std::mt19937 rng(2);
  std::normal_distribution<float> normal;
  for (int cols : {1, 7, 8, 15, 16, 17, 33, 100, 1280}) {
    for (int rows : {1, 2, 5, 9}) {
      for (int count = 1; count <= 9; ++count) {
        std::vector<float> a(static_cast<size_t>(rows * cols));
        for (auto& v : a) v = normal(rng);
        std::vector<std::vector<float>> x(count, std::vector<float>(cols));
        std::vector<std::vector<float>> out(count, std::vector<float>(rows));
        std::vector<const float*> xs;
        std::vector<float*> outs;
        for (int q = 0; q < count; ++q) {
          for (auto& v : x[q]) v = normal(rng);
          xs.push_back(x[q].data());
          outs.push_back(out[q].data());
        }
        DotProductsMany(a.data(), rows, cols, xs.data(), count, outs.data());
        for (int q = 0; q < count; ++q) {
          std::vector<float> one(static_cast<size_t>(rows));
          DotProducts(a.data(), rows, cols, x[q].data(), one.data());
          EXPECT_EQ(out[q], one) << "cols " << cols << " rows " << rows << " query " << q;
        }
      }
    }
  }
}

// Half rows give the bits of the float functions on the rows widened, for
// one query, several, and through a shared pass.
TEST(DotProductTest, HalfRowsMatchTheirWidenedFloatsBitForBit) {
  std::mt19937 rng(4);
  std::normal_distribution<float> normal(0.0f, 0.05f);
  for (int cols : {1, 7, 8, 15, 16, 17, 33, 1280}) {
    for (int rows : {1, 5, 9, 130}) {
      std::vector<float> raw(static_cast<size_t>(rows * cols)), wide(raw.size());
      for (auto& v : raw) v = normal(rng);
      std::vector<Half> half(raw.size());
      ToHalf(raw.data(), static_cast<int64_t>(raw.size()), half.data());
      ToFloat(half.data(), static_cast<int64_t>(half.size()), wide.data());
      const int count = 3;
      std::vector<std::vector<float>> x(count, std::vector<float>(cols));
      std::vector<std::vector<float>> got(count, std::vector<float>(rows));
      std::vector<const float*> xs;
      std::vector<float*> outs;
      for (int q = 0; q < count; ++q) {
        for (auto& v : x[q]) v = normal(rng);
        xs.push_back(x[q].data());
        outs.push_back(got[q].data());
      }
      DotProductsMany(half.data(), rows, cols, xs.data(), count, outs.data());
      for (int q = 0; q < count; ++q) {
        std::vector<float> want(static_cast<size_t>(rows)), one(want.size()), shared(want.size());
        DotProducts(wide.data(), rows, cols, x[q].data(), want.data());
        DotProducts(half.data(), rows, cols, x[q].data(), one.data());
        BatchedScan scan;
        scan.DotProducts(half.data(), rows, cols, x[q].data(), shared.data());
        EXPECT_EQ(got[q], want) << "cols " << cols << " rows " << rows;
        EXPECT_EQ(one, want) << "cols " << cols << " rows " << rows;
        EXPECT_EQ(shared, want) << "cols " << cols << " rows " << rows;
        EXPECT_EQ(DotProduct(half.data(), x[q].data(), cols),
                  DotProduct(wide.data(), x[q].data(), cols));
      }
    }
  }
}

TEST(DotProductTest, HalfRowsByHand) {
  // 1.5, −0.25 and 3 are halves exactly: 1.5·2 − 0.25·4 = 2; 3·2 + 1.5·4 = 12.
  const std::vector<Half> a = {ToHalf(1.5f), ToHalf(-0.25f), ToHalf(3.0f), ToHalf(1.5f)};
  const std::vector<float> x = {2, 4};
  std::vector<float> out(2);
  DotProducts(a.data(), 2, 2, x.data(), out.data());
  EXPECT_EQ(out, (std::vector<float>{2, 12}));
}

// rows_a spans three blocks of a pass (BatchedScan::kBlockRows), so waiting
// threads compute parts of other threads' scans.
TEST(BatchedScanTest, ConcurrentScansOfTwoMatricesGetTheirOwnExactResults) {
  std::mt19937 rng(3);
  std::normal_distribution<float> normal;
  const int cols = 96, rows_a = 300, rows_b = 20, threads = 8, per_thread = 150;
  std::vector<float> a(rows_a * cols), b(rows_b * cols);
  for (auto& v : a) v = normal(rng);
  for (auto& v : b) v = normal(rng);
  std::vector<std::vector<float>> queries(threads * per_thread, std::vector<float>(cols));
  for (auto& q : queries)
    for (auto& v : q) v = normal(rng);
  BatchedScan scan;
  std::vector<int> wrong(threads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (int i = 0; i < per_thread; ++i) {
        const std::vector<float>& x = queries[t * per_thread + i];
        const bool use_a = (t + i) % 3 != 0;
        const float* m = use_a ? a.data() : b.data();
        const int rows = use_a ? rows_a : rows_b;
        std::vector<float> got(rows), want(rows);
        scan.DotProducts(m, rows, cols, x.data(), got.data());
        DotProducts(m, rows, cols, x.data(), want.data());
        if (got != want) ++wrong[t];
      }
    });
  }
  for (auto& th : pool) th.join();
  for (int t = 0; t < threads; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
  const BatchedScan::Counts counts = scan.counts();
  EXPECT_EQ(counts.scans, threads * per_thread);
  EXPECT_GE(counts.passes, 1);
  EXPECT_LE(counts.passes, counts.scans);
}

}  // namespace
}  // namespace kenning::search
