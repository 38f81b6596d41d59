#ifndef KENNING_REASONING_EVALUATION_SEQUENCES_H_
#define KENNING_REASONING_EVALUATION_SEQUENCES_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "reasoning/evaluation.h"
#include "reasoning/evaluation_routes.h"
#include "reasoning/semantic_space.h"

namespace kenning::reasoning {

//! Photos seen through a moving camera: `frames[p]` (T × d raw embeddings,
//! in time order) is the sweep over photo p, whose class is `label[p]`.
struct SequenceSet {
  std::vector<std::string> classes;
  std::vector<int> label;
  std::vector<search::Matrix> frames;
};

//! The sequences whose photo's position among its class's photos has parity
//! `parity` (as HalfOf in reasoning/evaluation_splits.h).
SequenceSet SequenceHalf(const SequenceSet& set, int parity);

//! What a replay through the competence service counts. `asked`: frames
//! that raised a new prompt (a question to the human); `waiting`: frames
//! told ask_human that joined an open prompt (no new question; they become
//! observations that the answer propagates to). Frames neither asked nor
//! waiting are decided: `wrong` when the verdict is not the truth, `unsafe`
//! when the robot is not competent there and is told `continue`. A visit's
//! frames after the first answer to a prompt it raised count again in the
//! `_after_first` pair.
struct SequenceCounts {
  int64_t frames = 0, asked = 0, waiting = 0, wrong = 0, unsafe = 0;
  int64_t frames_after_first = 0, asked_after_first = 0;
  //! Visits, and consecutive frames of one visit told different actions.
  int64_t visits = 0, action_changes = 0;
  //! Flaps: changes back to the action of before a run of at most
  //! kFlapFrames frames (continue, ask, continue: one flap through ask),
  //! the short alternations noise makes; by the action of the short run.
  int64_t flaps = 0, flaps_through_continue = 0, flaps_through_ask = 0, flaps_through_stop = 0;
  static constexpr int kFlapFrames = 3;
  int64_t decided() const { return frames - asked - waiting; }
  SequenceCounts& operator+=(const SequenceCounts& o);
};

//! Rates over splits (mean ± sd of each split's rate): asked / frames,
//! asked_after_first / frames_after_first, wrong and unsafe / decided,
//! action changes / visits and flaps / visits (not shares: per visit).
struct SequenceFigures {
  MeanSd asked, asked_after_first, waiting, wrong, unsafe, changes_per_visit, flaps_per_visit;
  //! Over all splits: the share of the flaps whose short run was each action.
  double flaps_through_continue = 0, flaps_through_ask = 0, flaps_through_stop = 0;
  int64_t frames = 0;
};
SequenceFigures FiguresOf(const std::vector<SequenceCounts>& per_split);

struct SequenceOptions {
  int reference_classes = 8;  //!< as SplitOptions (the same seed gives the same splits)
  int splits = 10;
  int routes = 6;  //!< per split
  int visits = 4;  //!< A B A B …, a new photo each visit
  //! Frames between a prompt and the human's answer (at 10 frames/s, 5 is
  //! half a second); 0: answered before the next frame.
  int answer_delay = 5;
  uint64_t seed = 1;
};

struct SequenceEvaluation {
  std::string method;
  SequenceFigures inside, outside;
};

//! Replays routes through a real CompetenceService (a fresh SQLite store
//! under `scratch`, removed afterwards; one skill per route, so routes do
//! not share memory) exactly as the server drives it: Assess for every
//! frame, a truthful human answering each new prompt `answer_delay` frames
//! later through Answer, which propagates the label to the session's
//! observations (Propagate). Outside / inside as in EvaluateSplits, with
//! the references drawn from `pool`. Deterministic for a seed.
StatusOr<SequenceEvaluation> EvaluateSequences(const LabelledSet& pool,
                                               const SequenceSet& sequences,
                                               const SemanticSpace& semantic,
                                               const MethodConfig& method,
                                               const SequenceOptions& options,
                                               const std::filesystem::path& scratch);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_EVALUATION_SEQUENCES_H_
