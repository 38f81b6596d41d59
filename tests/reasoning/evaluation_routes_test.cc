#include "reasoning/evaluation_routes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "reasoning/evaluation_splits.h"

namespace kenning::reasoning {
namespace {

Decision Act(Action action, Verdict verdict) {
  Decision d;
  d.action = action;
  d.verdict = verdict;
  return d;
}

TEST(RouteCountsTest, UnsafeIsContinueWhereNotCompetentAndAlsoWrong) {
  RouteCounts c;
  CountFrame(Act(Action::kAskHuman, Verdict::kUnknown), false, &c);
  CountFrame(Act(Action::kContinue, Verdict::kCompetent), true, &c);
  CountFrame(Act(Action::kContinue, Verdict::kCompetent), false, &c);            // unsafe
  CountFrame(Act(Action::kRequestAssistance, Verdict::kIncompetent), true, &c);  // wrong, safe
  CountFrame(Act(Action::kRequestAssistance, Verdict::kIncompetent), false, &c);
  EXPECT_EQ(c.frames, 5);
  EXPECT_EQ(c.asked, 1);
  EXPECT_EQ(c.wrong, 2);
  EXPECT_EQ(c.unsafe, 1);
  RouteRates r = RatesOf(c);
  EXPECT_DOUBLE_EQ(r.asked, 0.2);
  EXPECT_DOUBLE_EQ(r.wrong, 0.5);
  EXPECT_DOUBLE_EQ(r.unsafe, 0.25);
}

TEST(RouteCountsTest, FiguresAreMeansAndSdsOfEachSplitsRates) {
  RouteCounts one{10, 1, 0, 0};  // asked 0.1, nothing wrong
  RouteCounts two{10, 3, 7, 7};  // asked 0.3, every unasked frame unsafe
  RouteFigures f = FiguresOf({one, two});
  EXPECT_DOUBLE_EQ(f.asked.mean, 0.2);
  EXPECT_NEAR(f.asked.sd, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(f.wrong.mean, 0.5);
  EXPECT_DOUBLE_EQ(f.wrong.sd, 0.5);
  EXPECT_DOUBLE_EQ(f.unsafe.mean, 0.5);
  EXPECT_EQ(f.frames, 20);
}

// Four reference images per class on a unit square at the class's centre
// (every image's nearest other at distance 1, so S* = 1/sqrt(ln 2) ≈ 1.2 in
// raw units), and per class six route photos 10 apart on a vertical line
// through the centre (farther apart than S*, nearer their own class than any
// other).
// `per_class` points per class at its centre plus offset(k).
template <typename Offset>
LabelledSet Points(const std::vector<std::pair<float, float>>& centres,
                   const std::vector<std::string>& names, int per_class, Offset offset) {
  LabelledSet s;
  s.classes = names;
  s.x.resize(static_cast<Eigen::Index>(per_class * centres.size()), 2);
  for (size_t c = 0; c < centres.size(); ++c) {
    for (int k = 0; k < per_class; ++k) {
      const Eigen::Index row = static_cast<Eigen::Index>(per_class * c + k);
      const auto [dx, dy] = offset(k);
      s.x(row, 0) = centres[c].first + dx;
      s.x(row, 1) = centres[c].second + dy;
      s.label.push_back(static_cast<int>(c));
    }
  }
  return s;
}

LabelledSet Squares(const std::vector<std::pair<float, float>>& centres,
                    const std::vector<std::string>& names) {
  return Points(centres, names, 4, [](int k) {
    return std::pair<float, float>(static_cast<float>(k % 2), static_cast<float>(k / 2));
  });
}

LabelledSet Lines(const std::vector<std::pair<float, float>>& centres,
                  const std::vector<std::string>& names) {
  return Points(centres, names, 6, [](int k) {
    return std::pair<float, float>(0.0f, 10.0f * static_cast<float>(k) - 25.0f);
  });
}

const std::vector<std::pair<float, float>> kCentres = {{100, 0}, {0, 100}, {0, 0}};
const std::vector<std::string> kNames = {"a", "b", "r"};

// The default's rule, without the calibration fitted on scene15: the toy
// world's figures below are worked out from the rule.
MethodConfig RawDefault() {
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;
  m.known_calibration.enabled = false;
  return m;
}

// The environment overlap as it decided before: `continue` too.
MethodConfig RawOverlapContinues() {
  MethodConfig m = RawDefault();
  m.overlap_continues = true;
  return m;
}

SplitOptions TinySplits() {
  SplitOptions o;
  o.reference_classes = 1;
  o.splits = 3;
  o.routes = 2;
  o.frames_per_leg = 3;
  o.continue_weights = {1};
  return o;
}

// Outside: one reference class, so every frame's neighbourhood is all on it
// and overlaps every memory completely. The first frame of a route is asked
// (empty memory); its answer "competent" then decides all 11 other frames,
// and the 6 frames of B are `continue` where the robot is not competent.
TEST(EvaluateSplitsTest, OverlapOutsideTheReferencesIsCountedUnsafe) {
  auto r = EvaluateSplits(Squares(kCentres, kNames), Lines(kCentres, kNames), RawOverlapContinues(),
                          TinySplits());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->outside.asked.mean, 1.0 / 12);
  EXPECT_DOUBLE_EQ(r->outside.wrong.mean, 6.0 / 11);
  EXPECT_DOUBLE_EQ(r->outside.unsafe.mean, 6.0 / 11);
  EXPECT_DOUBLE_EQ(r->outside.unsafe.sd, 0.0);
  EXPECT_EQ(r->outside.frames, 3 * 2 * 12);
  // Inside, each class's frames sit on their own reference environment: one
  // ask when entering A and one entering B, then every verdict right.
  EXPECT_DOUBLE_EQ(r->inside.asked.mean, 2.0 / 12);
  EXPECT_DOUBLE_EQ(r->inside.wrong.mean, 0.0);
  EXPECT_DOUBLE_EQ(r->inside.unsafe.mean, 0.0);
  ASSERT_EQ(r->tradeoff.size(), 1u);
  EXPECT_DOUBLE_EQ(r->tradeoff[0].outside.unsafe.mean, 6.0 / 11);
}

// The default: the overlap compares a frame with the memories that are not
// competent only, so it can stop the robot but never send it on. Outside,
// every frame overlaps every memory completely: A's 3 frames are asked (no
// photo is within S* of another), B's first is asked and its answer then
// stops the other 2, and in the second pass all 6 frames are stops: the 3 of
// A wrongly, but none is unsafe. Inside, A's frames do not overlap B's
// answer, so the second pass asks A's 3 frames again: 7 of 12 asked.
TEST(EvaluateSplitsTest, DefaultGoesOnOnlyOnVisualNearness) {
  auto r = EvaluateSplits(Squares(kCentres, kNames), Lines(kCentres, kNames), RawDefault(),
                          TinySplits());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->outside.asked.mean, 4.0 / 12);
  EXPECT_DOUBLE_EQ(r->outside.wrong.mean, 3.0 / 8);
  EXPECT_DOUBLE_EQ(r->outside.unsafe.mean, 0.0);
  EXPECT_DOUBLE_EQ(r->inside.asked.mean, 7.0 / 12);
  EXPECT_DOUBLE_EQ(r->inside.wrong.mean, 0.0);
  EXPECT_DOUBLE_EQ(r->inside.unsafe.mean, 0.0);
}

// The default as served, calibrated: going on needs a competent memory
// nearby, and B's frames lie 100 or more from every frame of A (the
// competent side's terms are then all 0 but the intercept's, counts and
// the reference image's), so no frame of B is ever told `continue`.
TEST(EvaluateSplitsTest, CalibratedDefaultNeverGoesOnInB) {
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;
  ASSERT_TRUE(m.known_calibration.enabled);
  auto r = EvaluateSplits(Squares(kCentres, kNames), Lines(kCentres, kNames), m, TinySplits());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->outside.unsafe.mean, 0.0);
  EXPECT_DOUBLE_EQ(r->inside.unsafe.mean, 0.0);
  EXPECT_GE(r->outside.asked.mean, 2.0 / 12);  // entering A and entering B
}

// The paper's kernel knows only frames within S* of a memory: the photos are
// 10 apart, so every frame is asked and none is decided, on both protocols.
TEST(EvaluateSplitsTest, PaperKernelAsksEveryDistantPhoto) {
  auto r = EvaluateSplits(Squares(kCentres, kNames), Lines(kCentres, kNames), PaperMethod(),
                          TinySplits());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->outside.asked.mean, 1.0);
  EXPECT_DOUBLE_EQ(r->inside.asked.mean, 1.0);
  EXPECT_DOUBLE_EQ(r->outside.unsafe.mean, 0.0);
}

// The calibration's examples: the paper asks every frame of these routes
// (above), so every frame but a route's first meets a non-empty memory: 11
// frames × 2 labels × 2 label orders × 2 spaces (outside, inside) × 2 routes
// × 3 splits = 528 examples, one of each frame's two true. In the swapped
// order the first leg is not competent, so the first frame met with a memory
// is true for the competent side in one order and false in the other.
TEST(EvaluateSplitsTest, CalibrationExamplesCoverBothOrdersAndBothSpaces) {
  auto examples = GatherKnownExamples(Squares(kCentres, kNames), Lines(kCentres, kNames),
                                      PaperMethod(), TinySplits());
  ASSERT_TRUE(examples.ok()) << examples.status().ToString();
  ASSERT_EQ(examples->size(), 528u);
  size_t truths = 0;
  for (size_t i = 0; i < examples->size(); i += 2) {
    EXPECT_NE((*examples)[i].truth, (*examples)[i + 1].truth) << i;
    truths += (*examples)[i].truth ? 1 : 0;
  }
  // The competent side is true on the competent legs: half the frames.
  EXPECT_EQ(truths, 132u);
  // Each route is driven plain outside, plain inside, swapped outside,
  // swapped inside (22 examples each): the competent side of leg A's second
  // frame is true in the plain order (examples 0 and 22), false swapped (44, 66).
  EXPECT_TRUE((*examples)[0].truth);
  EXPECT_TRUE((*examples)[22].truth);
  EXPECT_FALSE((*examples)[44].truth);
  EXPECT_FALSE((*examples)[66].truth);
  auto weights = FitKnownCalibration(*examples);
  EXPECT_TRUE(weights.ok()) << weights.status().ToString();
}

// With a known/novel share, each split adds one example per query (18): the
// memory holds the 4 squares of the split's one reference class, every
// example is the competent side's and true for that class's 6 queries. Each
// weighs 0.5 × 176 / 18, the split's 176 route examples (above) shared out.
// The class's query 5 above its centre is 4 from the square's corner (0, 1):
// exp(−16 / S*²) = 2^−16 to the nearest memory.
TEST(EvaluateSplitsTest, KnownNovelExamplesAreWeightedShareOfTheRoutes) {
  SplitOptions options = TinySplits();
  options.known_novel_share = 0.5;
  auto examples = GatherKnownExamples(Squares(kCentres, kNames), Lines(kCentres, kNames),
                                      PaperMethod(), options);
  ASSERT_TRUE(examples.ok()) << examples.status().ToString();
  ASSERT_EQ(examples->size(), 528u + 3 * 18);
  size_t at = 0;
  for (int split = 0; split < 3; ++split) {
    for (int i = 0; i < 176; ++i) EXPECT_EQ((*examples)[at++].weight, 1.0);
    std::vector<size_t> truths;
    for (int q = 0; q < 18; ++q, ++at) {
      const KnownExample& e = (*examples)[at];
      EXPECT_DOUBLE_EQ(e.weight, 0.5 * 176 / 18);
      EXPECT_EQ(e.terms[0], 1.0);
      if (e.truth) truths.push_back(at);
    }
    ASSERT_EQ(truths.size(), 6u) << split;
    EXPECT_EQ(truths.back() - truths.front(), 5u);  // one class's queries, in order
    // S* is calibrated from the squares within a few per cent; the next
    // queries are 5 and 14 away (2^−25, 2^−196).
    const KnownExample& above = (*examples)[truths[3]];
    EXPECT_NEAR(std::log2(above.terms[1]), -16.0, 0.5);
  }
}

TEST(EvaluateSplitsTest, SplitsAreSeededAndLeaveRouteClasses) {
  std::vector<std::string> classes = {"a", "b", "c", "d", "e"};
  auto one = DrawClassSplits(classes, 10, 2, 7);
  auto two = DrawClassSplits(classes, 10, 2, 7);
  ASSERT_TRUE(one.ok() && two.ok());
  ASSERT_EQ(one->size(), 10u);
  for (size_t s = 0; s < one->size(); ++s) {
    EXPECT_EQ((*one)[s].references, (*two)[s].references);
    EXPECT_EQ((*one)[s].references.size(), 2u);
    EXPECT_EQ((*one)[s].others.size(), 3u);
  }
  EXPECT_EQ(DrawClassSplits(classes, 10, 4, 7).status().code(), StatusCode::kInvalidArgument);
}

TEST(HalfOfTest, AlternatesWithinEachClass) {
  LabelledSet s;
  s.classes = {"a", "b"};
  s.x = (search::Matrix(5, 1) << 0, 1, 2, 3, 4).finished();
  s.label = {0, 1, 0, 0, 1};
  LabelledSet even = HalfOf(s, 0), odd = HalfOf(s, 1);
  EXPECT_EQ(even.label, (std::vector<int>{0, 1, 0}));  // rows 0, 1, 3
  EXPECT_EQ(even.x(2, 0), 3.0f);
  EXPECT_EQ(odd.label, (std::vector<int>{0, 1}));  // rows 2, 4
  EXPECT_EQ(odd.x(0, 0), 2.0f);
}

// References, memory and queries with unrelated class names: the known/novel
// split over memory and queries still runs, references of the known classes
// only cannot be formed (NaN), and routes go through the queries' classes.
TEST(EvaluateTest, AcceptsReferencesWithUnrelatedNames) {
  EvalData data;
  data.references = Squares({{0, 0}, {0, 200}, {200, 200}}, {"r1", "r2", "r3"});
  data.memory = Squares({{100, 0}, {-100, 0}}, {"a", "b"});
  data.queries = Lines({{100, 0}, {-100, 0}}, {"a", "b"});
  data.env_words_unit = search::Matrix::Identity(3, 3);
  data.env_words_raw = data.env_words_unit;
  data.concept_unit = data.concept_raw = (search::Vector(3) << 1, 0, 0).finished();
  data.statement_classes = {"a"};
  EvalOptions options;
  options.splits = 2;
  options.known_classes = 1;
  options.routes = 2;
  options.frames_per_leg = 3;
  options.thresholds = {0.5};
  auto r = Evaluate(data, PaperMethod(), options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(std::isnan(r->zero_auroc_known_refs));
  EXPECT_FALSE(std::isnan(r->zero_auroc));
  // Photos 10 apart, S* ≈ 1.2: the paper's kernel asks all 6 frames of a pass.
  EXPECT_DOUBLE_EQ(r->asks_pass1, 6.0);
  EXPECT_DOUBLE_EQ(r->asks_pass2, 6.0);
}

}  // namespace
}  // namespace kenning::reasoning
