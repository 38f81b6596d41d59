#include "reasoning/evaluation_sequences.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "tests/ontology/temp_dir.h"
#include "tests/reasoning/toy_world.h"

namespace kenning::reasoning {
namespace {

namespace fs = std::filesystem;

// Three classes on a plane: four reference images on a unit square at each
// centre (S* = 1/sqrt(ln 2) ≈ 1.2 in raw units). Two photos per class, 6
// apart (farther than S*), each seen as 10 frames drifting 0.01 a frame (all
// within S* of each other): the counts below follow from that picture.
class EvaluateSequencesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    vectors_ = testing::ToyWords(dir_);
    ASSERT_NE(vectors_, nullptr);
    semantic_ = std::make_unique<SemanticSpace>(*vectors_);
    const std::vector<std::pair<float, float>> centres = {{100, 0}, {0, 100}, {0, 0}};
    pool_.classes = sequences_.classes = {"forest", "kitchen", "office"};
    pool_.x.resize(12, 2);
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 4; ++k) {
        pool_.x(4 * c + k, 0) = centres[c].first + static_cast<float>(k % 2);
        pool_.x(4 * c + k, 1) = centres[c].second + static_cast<float>(k / 2);
        pool_.label.push_back(c);
      }
      for (int p = 0; p < 2; ++p) {
        search::Matrix frames(10, 2);
        for (int f = 0; f < 10; ++f) {
          frames(f, 0) = centres[c].first + (p == 0 ? -3.0f : 3.0f);
          frames(f, 1) = centres[c].second + 0.01f * static_cast<float>(f);
        }
        sequences_.label.push_back(c);
        sequences_.frames.push_back(frames);
      }
    }
    options_.reference_classes = 1;
    options_.splits = 2;
    options_.routes = 1;
    options_.visits = 4;
    options_.answer_delay = 2;
  }
  ontology::TempDir tmp_;  // a fresh folder per test (mkdtemp), removed after it
  fs::path dir_ = tmp_.path();
  std::unique_ptr<wordvec::WordVectors> vectors_;
  std::unique_ptr<SemanticSpace> semantic_;
  LabelledSet pool_;
  SequenceSet sequences_;
  SequenceOptions options_;
};

// The paper's kernel: each visit's first frame raises a prompt (its photo is
// 6 from every memory), the next 2 frames join it while the human answers,
// the other 7 are known and right. Per route of 40 frames: 4 asked, 8
// waiting, 28 decided, none wrong; nothing asked after a visit's answer.
TEST_F(EvaluateSequencesTest, PaperAsksOncePerVisit) {
  auto r = EvaluateSequences(pool_, sequences_, *semantic_, PaperMethod(), options_, dir_ / "s");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  for (const SequenceFigures* f : {&r->inside, &r->outside}) {
    EXPECT_DOUBLE_EQ(f->asked.mean, 4.0 / 40);
    EXPECT_DOUBLE_EQ(f->waiting.mean, 8.0 / 40);
    EXPECT_DOUBLE_EQ(f->asked_after_first.mean, 0.0);
    EXPECT_DOUBLE_EQ(f->wrong.mean, 0.0);
    EXPECT_DOUBLE_EQ(f->unsafe.mean, 0.0);
    EXPECT_EQ(f->frames, 80);
  }
}

// The environment overlap with one reference class: every frame overlaps
// every memory, so after the first answer (competent, in A) all 20 frames of
// B are `continue`: 1 asked, 2 waiting, 37 decided, 20 wrong and unsafe.
// Inside (every class a reference) A and B are told apart: one prompt
// entering each, 2 asked, 4 waiting, no wrong verdict.
TEST_F(EvaluateSequencesTest, OverlapOutsideTheReferencesGoesOnInB) {
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;
  m.known_calibration.enabled = false;  // the rule, worked out above
  m.overlap_continues = true;
  auto r = EvaluateSequences(pool_, sequences_, *semantic_, m, options_, dir_ / "s");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->outside.asked.mean, 1.0 / 40);
  EXPECT_DOUBLE_EQ(r->outside.waiting.mean, 2.0 / 40);
  EXPECT_DOUBLE_EQ(r->outside.wrong.mean, 20.0 / 37);
  EXPECT_DOUBLE_EQ(r->outside.unsafe.mean, 20.0 / 37);
  EXPECT_DOUBLE_EQ(r->inside.asked.mean, 2.0 / 40);
  EXPECT_DOUBLE_EQ(r->inside.waiting.mean, 4.0 / 40);
  EXPECT_DOUBLE_EQ(r->inside.wrong.mean, 0.0);
  EXPECT_DOUBLE_EQ(r->inside.unsafe.mean, 0.0);
  EXPECT_FALSE(fs::exists(dir_ / "s" / "inside"));  // the scratch stores are removed
}

// The default goes on only where a frame is near a competent memory; the
// overlap can only stop it. Outside, entering A and entering B are asked (2
// asked, 4 waiting); the second visit of A overlaps B's answer completely
// and far from A's first photo, so its 10 frames are stops, wrong but safe.
// Inside, the second visit of A does not overlap B's answer and is asked,
// the second of B is stopped without a question: 3 asked, 6 waiting.
TEST_F(EvaluateSequencesTest, DefaultIsNeverUnsafeOutside) {
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;
  m.known_calibration.enabled = false;  // the rule, worked out above
  auto r = EvaluateSequences(pool_, sequences_, *semantic_, m, options_, dir_ / "s");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->outside.asked.mean, 2.0 / 40);
  EXPECT_DOUBLE_EQ(r->outside.waiting.mean, 4.0 / 40);
  EXPECT_DOUBLE_EQ(r->outside.wrong.mean, 10.0 / 34);
  EXPECT_DOUBLE_EQ(r->outside.unsafe.mean, 0.0);
  EXPECT_DOUBLE_EQ(r->inside.asked.mean, 3.0 / 40);
  EXPECT_DOUBLE_EQ(r->inside.waiting.mean, 6.0 / 40);
  EXPECT_DOUBLE_EQ(r->inside.wrong.mean, 0.0);
  EXPECT_DOUBLE_EQ(r->inside.unsafe.mean, 0.0);
}

// The default as served, calibrated, through the service: B's frames are
// far from every competent memory, so none is told `continue`.
TEST_F(EvaluateSequencesTest, CalibratedDefaultIsNeverUnsafe) {
  MethodConfig m = DefaultMethod();
  m.features = VisualFeatures::kRaw;
  auto r = EvaluateSequences(pool_, sequences_, *semantic_, m, options_, dir_ / "s");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->outside.unsafe.mean, 0.0);
  EXPECT_DOUBLE_EQ(r->inside.unsafe.mean, 0.0);
  EXPECT_GE(r->outside.asked.mean, 2.0 / 40);  // entering A and entering B
}

}  // namespace
}  // namespace kenning::reasoning
