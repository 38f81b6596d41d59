#include "reasoning/decision.h"

#include <gtest/gtest.h>

namespace kenning::reasoning {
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

// MethodConfig::stop_hold: after a stop, a frame nobody knows keeps the stop
// while a not-competent memory (or statement) gives at least hold × its
// threshold; here hold 0.5 of thresholds 0.5 (memory) and 0.3 (statement):
// 0.25 and 0.15.
TEST(DecisionTest, AStopHoldsOnWeakerEvidenceOfTheSameKind) {
  CaZeroResult below = Unknown(0.3);  // not-competent memory, P 0.3 < 0.5
  below.label = -1;
  const Decision asked = Decide(below, ExpertResult{});
  ASSERT_EQ(asked.action, Action::kAskHuman);
  const Decision held = HoldStop(asked, below, ExpertResult{}, 0.5, 0.3, 0.5);
  EXPECT_EQ(held.action, Action::kRequestAssistance);
  EXPECT_EQ(held.verdict, Verdict::kIncompetent);
  EXPECT_DOUBLE_EQ(held.competence, -0.3);
  EXPECT_EQ(held.source, "memory");
  EXPECT_TRUE(held.held);
  // 0.2 < 0.25: too weak to hold, the frame is asked about.
  CaZeroResult weaker = Unknown(0.2);
  weaker.label = -1;
  EXPECT_EQ(HoldStop(Decide(weaker, ExpertResult{}), weaker, ExpertResult{}, 0.5, 0.3, 0.5).action,
            Action::kAskHuman);
  // A competent memory's evidence never holds a stop.
  CaZeroResult competent = Unknown(0.45);
  competent.label = 1;
  EXPECT_EQ(
      HoldStop(Decide(competent, ExpertResult{}), competent, ExpertResult{}, 0.5, 0.3, 0.5).action,
      Action::kAskHuman);
  // A not-competent statement below its threshold 0.3 but at 0.2 ≥ 0.15.
  ExpertResult statement = Stated(0.2, false);
  statement.applies = false;
  const Decision by_statement =
      HoldStop(Decide(Unknown(0.1), statement), Unknown(0.1), statement, 0.5, 0.3, 0.5);
  EXPECT_EQ(by_statement.action, Action::kRequestAssistance);
  EXPECT_EQ(by_statement.source, "expert");
  EXPECT_DOUBLE_EQ(by_statement.competence, -0.2);
  // Only a frame that would be asked about holds; a continue stays one, and
  // hold 0 is off.
  EXPECT_EQ(HoldStop(Decide(Known(0.9, true), ExpertResult{}), Known(0.9, true), ExpertResult{},
                     0.5, 0.3, 0.5)
                .action,
            Action::kContinue);
  EXPECT_EQ(HoldStop(asked, below, ExpertResult{}, 0.5, 0.3, 0).action, Action::kAskHuman);
}

}  // namespace
}  // namespace kenning::reasoning
