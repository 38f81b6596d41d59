#include "base/status.h"

#include <gtest/gtest.h>

#include <string>

#include "base/sha256.h"
#include "base/status_or.h"

namespace kenning {
namespace {

StatusOr<int> ParsePositive(int v) {
  if (v <= 0) return InvalidArgumentError("value must be positive, got " + std::to_string(v));
  return v;
}

StatusOr<int> Doubled(int v) {
  KENNING_ASSIGN_OR_RETURN(int x, ParsePositive(v));
  return 2 * x;
}

Status CheckBoth(int a, int b) {
  KENNING_RETURN_IF_ERROR(ParsePositive(a).status());
  KENNING_RETURN_IF_ERROR(ParsePositive(b).status());
  return Status::Ok();
}

TEST(StatusTest, OkHasNoMessage) {
  Status s(StatusCode::kOk, "ignored");
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.message(), "");
  EXPECT_EQ(s.ToString(), "ok");
}

TEST(StatusTest, ErrorCarriesCodeNameAndContext) {
  Status s = NotFoundError("word 'zzz' is not in the vocabulary");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_EQ(s.ToString(), "not_found: word 'zzz' is not in the vocabulary");
  EXPECT_EQ(s.WithContext("vectors.kvec").message(),
            "vectors.kvec: word 'zzz' is not in the vocabulary");
  EXPECT_EQ(StatusCodeName(StatusCode::kResourceExhausted), "resource_exhausted");
}

TEST(StatusOrTest, PropagatesValuesAndErrors) {
  EXPECT_EQ(*Doubled(21), 42);
  StatusOr<int> bad = Doubled(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.status().message(), "value must be positive, got -1");
  EXPECT_TRUE(CheckBoth(1, 2).ok());
  EXPECT_EQ(CheckBoth(1, 0).message(), "value must be positive, got 0");
}

TEST(StatusOrTest, OkStatusWithoutValueIsInternal) {
  StatusOr<int> s{Status::Ok()};
  EXPECT_EQ(s.status().code(), StatusCode::kInternal);
}

// Digests of the FIPS 180-2 examples.
TEST(Sha256Test, KnownDigests) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  Sha256 h;
  h.Update("ab");
  h.Update("c");
  EXPECT_EQ(HexEncode(h.Final()), Sha256Hex("abc"));
}

}  // namespace
}  // namespace kenning
