#include "search/embedder_validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace kenning::search {
namespace {

TEST(EmbedderValidationTest, AcceptsFiniteVectorOfRightDimension) {
  std::vector<float> v = {0.5f, -1.0f, 3.0f};
  EXPECT_TRUE(ValidateEmbedding(v, 3).ok());
  std::vector<double> d = {0.5, -1.0, 3.0};
  StatusOr<Vector> out = SuppliedEmbedding(d, 3);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ((*out)[1], -1.0f);
}

TEST(EmbedderValidationTest, WrongDimensionSaysExpectedAndGot) {
  std::vector<float> v(512, 0.0f);
  Status s = ValidateEmbedding(v, 1280);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("expected 1280"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("got 512"), std::string::npos) << s.message();
}

TEST(EmbedderValidationTest, NanAndInfNameTheIndex) {
  std::vector<float> v = {1, 2, std::nanf(""), 4};
  Status s = ValidateEmbedding(v, 4);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("index 2 is NaN"), std::string::npos) << s.message();
  std::vector<double> d = {1, -std::numeric_limits<double>::infinity(), 3};
  Status t = SuppliedEmbedding(d, 3).status();
  EXPECT_NE(t.message().find("index 1 is -Inf"), std::string::npos) << t.message();
}

TEST(EmbedderValidationTest, DoubleOutsideFloatRangeIsRejected) {
  std::vector<double> d = {1, 2, 1e300};
  Status s = SuppliedEmbedding(d, 3).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("index 2"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace kenning::search
