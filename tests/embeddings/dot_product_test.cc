#include "embeddings/dot_product.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace kenning {
namespace {

TEST(DotProductTest, RowsOfABlockMatchSingleDotsBitForBit) {
  std::mt19937 rng(1);
  std::normal_distribution<float> normal;
  for (int cols : {1, 7, 8, 15, 1280}) {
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

}  // namespace
}  // namespace kenning
