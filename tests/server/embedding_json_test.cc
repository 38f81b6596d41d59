#include "server/embedding_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <nlohmann/json.hpp>

namespace kenning::server {
namespace {

TEST(EmbeddingJsonTest, TakesTheTopLevelArrayOutAndLeavesTheRest) {
  auto split =
      SplitEmbedding(R"( {"robot":"r1", "embedding" : [1, -0.5, 2e1,0], "session":"s"} )", 10);
  ASSERT_TRUE(split);
  ASSERT_EQ(split->embedding.size(), 4);
  EXPECT_EQ(split->embedding[0], 1.0f);
  EXPECT_EQ(split->embedding[1], -0.5f);
  EXPECT_EQ(split->embedding[2], 20.0f);
  EXPECT_EQ(split->embedding[3], 0.0f);
  EXPECT_EQ(split->rest, R"( {"robot":"r1", "embedding" : null, "session":"s"} )");
}

TEST(EmbeddingJsonTest, OnlyTheTopLevelMemberCounts) {
  // A nested "embedding" and one spelled inside a string are other values.
  auto split = SplitEmbedding(
      R"({"robot":"a\",\"embedding\":[9]","context":{"embedding":[7,8]},"embedding":[3]})", 10);
  ASSERT_TRUE(split);
  ASSERT_EQ(split->embedding.size(), 1);
  EXPECT_EQ(split->embedding[0], 3.0f);
  EXPECT_EQ(split->rest,
            R"({"robot":"a\",\"embedding\":[9]","context":{"embedding":[7,8]},"embedding":null})");
}

TEST(EmbeddingJsonTest, AnythingUnusualIsLeftToTheOrdinaryParser) {
  for (const char* body : {
           R"({"robot":"r"})",                      // no embedding
           R"({"embe\u0064ding":[1]})",             // an escaped key
           R"({"embedding":[1],"embedding":[2]})",  // a repeated key
           R"({"embedding":[]})",                   // empty
           R"({"embedding":[[1]]})",                // nested
           R"({"embedding":["1"]})",                // a string element
           R"({"embedding":[1,]})",                 // trailing comma
           R"({"embedding":[01]})",
           R"({"embedding":[1.]})",
           R"({"embedding":[.5]})",
           R"({"embedding":[+1]})",
           R"({"embedding":[NaN]})",
           R"({"embedding":[1e]})",
           R"({"embedding":[1e39]})",     // finite as a double, not as a float
           R"({"embedding":[1e400]})",    // not even as a double
           R"({"embedding":[1,2,3,4]})",  // more than the limit of 3
           R"({"embedding":[1])",         // unterminated object
           R"({"embedding" [1]})",        // no colon
           R"([1,2])",
           R"("embedding")",
           "",
       }) {
    EXPECT_FALSE(SplitEmbedding(body, 3)) << body;
  }
}

TEST(EmbeddingJsonTest, MalformedRestStaysMalformed) {
  auto split = SplitEmbedding(R"({"embedding":[1],"x":})", 10);
  ASSERT_TRUE(split);
  EXPECT_TRUE(nlohmann::json::parse(split->rest, nullptr, false).is_discarded());
}

// Values worked out by hand: decimal → nearest double → nearest float, the
// sign of zero kept, leading zeros of a fraction adding no digits.
TEST(EmbeddingJsonTest, ShortDecimalsRoundLikeLiterals) {
  auto split = SplitEmbedding(
      R"({"embedding":[0.1,-0.0,0.0000012,-2.5,123456789012345,0.000000000000000000000125]})", 10);
  ASSERT_TRUE(split);
  const search::Vector& e = split->embedding;
  ASSERT_EQ(e.size(), 6);
  EXPECT_EQ(e[0], 0.1f);
  EXPECT_EQ(e[1], 0.0f);
  EXPECT_TRUE(std::signbit(e[1]));
  EXPECT_EQ(e[2], 1.2e-6f);
  EXPECT_EQ(e[3], -2.5f);
  EXPECT_EQ(e[4], 123456789012345.0f);
  EXPECT_EQ(e[5], 1.25e-22f);
}

TEST(EmbeddingJsonTest, NumbersEqualTheOrdinaryParsersBitForBit) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> exponent(-40, 38);
  std::string text = R"({"embedding":[)";
  // Short fractions (the robots' usual form) and up to 15 significant digits
  // take the division path; exponents, longer mantissas and 23+ fraction
  // digits the general one.
  const char* formats[] = {"%.17g", "%.4f",  "%.9e", "%.0f",  "%.3E",
                           "%.15g", "%.16g", "%.6f", "%.22f", "%.23f"};
  constexpr int kFormats = sizeof formats / sizeof formats[0];
  for (int i = 0; i < 4000; ++i) {
    char buf[400];
    const double x = normal(rng) * std::pow(10.0, exponent(rng) / 4);
    std::snprintf(buf, sizeof buf, formats[i % kFormats], x);
    if (i) text += ",";
    text += buf;
  }
  text += "]}";
  auto split = SplitEmbedding(text, 5000);
  ASSERT_TRUE(split);
  const auto reference = nlohmann::json::parse(text)["embedding"];
  ASSERT_EQ(split->embedding.size(), static_cast<Eigen::Index>(reference.size()));
  for (size_t i = 0; i < reference.size(); ++i) {
    EXPECT_EQ(split->embedding[static_cast<Eigen::Index>(i)],
              static_cast<float>(reference[i].get<double>()))
        << reference[i].dump();
  }
}

}  // namespace
}  // namespace kenning::server
