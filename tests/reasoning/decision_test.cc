#include "reasoning/decision.h"

#include <gtest/gtest.h>

namespace kenning {
namespace {

CaZeroResult Known(double p, bool competent) {
  CaZeroResult z;
  z.p_known = p;
  z.has_nearest = true;
  z.nearest_competent = competent;
  z.competence = competent ? p : -p;
  z.verdict = competent ? Verdict::kCompetent : Verdict::kIncompetent;
  return z;
}

CaZeroResult Unknown(double p) {
  CaZeroResult z;
  z.p_known = p;
  return z;
}

ExpertResult Stated(double p, bool competent) {
  ExpertResult e;
  e.has_statements = true;
  e.applies = true;
  e.competent = competent;
  (competent ? e.p_competent : e.p_incompetent) = p;
  return e;
}

TEST(DecisionTest, NobodyKnowsAsksAHuman) {
  Decision d = Decide(Unknown(0.1), ExpertResult{});
  EXPECT_EQ(d.action, Action::kAskHuman);
  EXPECT_EQ(d.verdict, Verdict::kUnknown);
  EXPECT_EQ(d.source, "none");
}

TEST(DecisionTest, MemoryVerdictMapsToAction) {
  EXPECT_EQ(Decide(Known(0.9, true), ExpertResult{}).action, Action::kContinue);
  Decision d = Decide(Known(0.8, false), ExpertResult{});
  EXPECT_EQ(d.action, Action::kRequestAssistance);
  EXPECT_DOUBLE_EQ(d.competence, -0.8);
  EXPECT_EQ(d.source, "memory");
}

TEST(DecisionTest, StatementDecidesWhenMemoryDoesNotKnow) {
  Decision d = Decide(Unknown(0.2), Stated(0.7, false));
  EXPECT_EQ(d.action, Action::kRequestAssistance);
  EXPECT_DOUBLE_EQ(d.competence, -0.7);
  EXPECT_EQ(d.source, "expert");
  EXPECT_EQ(Decide(Unknown(0.2), Stated(0.6, true)).action, Action::kContinue);
}

TEST(DecisionTest, DisagreementGoesToTheLargerProbabilityTiesToIncompetent) {
  EXPECT_EQ(Decide(Known(0.9, true), Stated(0.6, false)).action, Action::kContinue);
  EXPECT_EQ(Decide(Known(0.6, true), Stated(0.9, false)).action, Action::kRequestAssistance);
  EXPECT_EQ(Decide(Known(0.6, true), Stated(0.6, false)).action, Action::kRequestAssistance);
  // Agreement keeps the memory as the source.
  EXPECT_EQ(Decide(Known(0.6, false), Stated(0.9, false)).source, "memory");
}

TEST(DecisionTest, StatementBelowThresholdDoesNotApply) {
  ExpertResult weak = Stated(0.2, false);
  weak.applies = false;
  EXPECT_EQ(Decide(Unknown(0.1), weak).action, Action::kAskHuman);
}

}  // namespace
}  // namespace kenning
