#include "reasoning/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace kenning::reasoning {
namespace {

// Six tight clusters, each on its own axis of 6-D (apart before and after L2
// normalisation): every evaluation has a clear answer.
LabelledSet Clusters(int per_class, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0, 0.05f);
  LabelledSet s;
  s.classes = {"forest", "coast", "kitchen", "office", "street", "bedroom"};
  s.x.resize(6 * per_class, 6);
  for (int c = 0; c < 6; ++c) {
    for (int k = 0; k < per_class; ++k) {
      int row = c * per_class + k;
      for (int j = 0; j < 6; ++j) s.x(row, j) = noise(rng);
      s.x(row, c) += 10.0f;
      s.label.push_back(c);
    }
  }
  return s;
}

TEST(EvaluationTest, SeparableClustersAreSolvedByTheEnvironmentOverlap) {
  EvalData data;
  data.references = Clusters(20, 1);
  data.memory = Clusters(20, 2);
  data.queries = Clusters(40, 3);
  // Word space: "nature" is the first axis; forest and coast lie on it.
  data.env_words_unit = search::Matrix::Zero(6, 3);
  for (int c = 0; c < 6; ++c) data.env_words_unit(c, c < 2 ? 0 : 1 + c % 2) = 1;
  data.env_words_raw = data.env_words_unit;
  data.concept_unit = data.concept_raw = (search::Vector(3) << 1, 0, 0).finished();
  data.statement_classes = {"forest", "coast"};
  EvalOptions options;
  options.splits = 3;
  options.known_classes = 3;
  options.routes = 5;
  options.frames_per_leg = 15;
  // With the overlap deciding `continue` as well (inside the references,
  // where these clusters are, that is what lets one answer cover its class).
  MethodConfig method = DefaultMethod();
  method.overlap_continues = true;
  method.known_calibration.enabled = false;
  auto r = Evaluate(data, method, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->zero_auroc, 1.0);
  EXPECT_DOUBLE_EQ(r->expert_auroc, 1.0);
  EXPECT_DOUBLE_EQ(r->expert_explained_in_class, 1.0);
  // One ask per environment on the first pass, none on the second, no mistakes.
  EXPECT_DOUBLE_EQ(r->asks_pass1, 2.0);
  EXPECT_DOUBLE_EQ(r->asks_pass2, 0.0);
  EXPECT_DOUBLE_EQ(r->wrong_unasked, 0.0);
  EXPECT_EQ(r->tradeoff.size(), options.thresholds.size());
}

}  // namespace
}  // namespace kenning::reasoning
