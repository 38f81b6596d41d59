#ifndef KENNING_REASONING_EVALUATION_SPLITS_H_
#define KENNING_REASONING_EVALUATION_SPLITS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "reasoning/evaluation.h"
#include "reasoning/evaluation_routes.h"
#include "reasoning/known_calibration.h"

namespace kenning::reasoning {

//! One class split: the classes whose images are the references, and the
//! others, which the routes drive through.
struct ClassSplit {
  std::vector<std::string> references, others;
};

//! `count` splits of `classes`, `reference_classes` of them references in
//! each (each split its own shuffle of one seeded generator): the same
//! arguments give the same splits. InvalidArgument unless
//! 1 ≤ reference_classes ≤ classes − 2.
StatusOr<std::vector<ClassSplit>> DrawClassSplits(const std::vector<std::string>& classes,
                                                  int count, int reference_classes, uint64_t seed);

//! The rows of `set` whose position among their class's rows (in row order)
//! has parity `parity` (0: the 1st, 3rd, …; 1: the 2nd, 4th, …): two
//! disjoint halves of a set, one to choose parameters on, one to report.
LabelledSet HalfOf(const LabelledSet& set, int parity);

struct SplitOptions {
  int reference_classes = 8;  //!< classes of the pool that are references in a split
  int splits = 10;
  int routes = 20;  //!< per split
  int frames_per_leg = 15;
  uint64_t seed = 1;
  //! Trade-off rows: the same routes at these MethodConfig::continue_weight.
  std::vector<double> continue_weights;
  //! GatherKnownExamples: the weight of each split's known/novel examples
  //! (KnownVsNovelExamples, outside the references) as a share of its route
  //! examples; 0, none.
  double known_novel_share = 0;
};

//! The route figures of one method on both protocols, over the same splits
//! and routes. Outside: the references are the pool's images of the split's
//! reference classes, and the routes go through the other classes, which
//! no reference image shows. Inside: the references are the whole pool
//! (every class), the routes the same.
struct SplitEvaluation {
  std::string method;
  RouteFigures inside, outside;
  //! CA-zero known/novel over all queries with the split's reference classes
  //! known (memory: their pool images) and references of those classes only.
  MeanSd auroc_known_refs, ece_known_refs;
  struct WeightRow {
    double weight = 1;
    RouteFigures inside, outside;
  };
  std::vector<WeightRow> tradeoff;
};

//! `pool` holds the reference images of every class (e.g. scene15 train),
//! `queries` the route frames, with the same class names (e.g. scene15
//! test). Routes A B A B as Drive replays them. Deterministic for a seed.
StatusOr<SplitEvaluation> EvaluateSplits(const LabelledSet& pool, const LabelledSet& queries,
                                         const MethodConfig& method, const SplitOptions& options);

//! Training examples for CA-zero's calibration (MethodConfig::
//! known_calibration) from the same splits and routes as EvaluateSplits,
//! outside and inside the references, each route driven twice (A competent
//! then B not, and the labels swapped, so neither label comes first): every
//! frame met with a non-empty memory gives both labels' terms, true for the
//! label of its environment. `policy` decides which frames are asked (and
//! join the memory with their truth), as Drive does without the stop hold.
//! With SplitOptions::known_novel_share, also the known/novel examples of
//! each split (the setting of SplitEvaluation::ece_known_refs), weighted.
StatusOr<std::vector<KnownExample>> GatherKnownExamples(const LabelledSet& pool,
                                                        const LabelledSet& queries,
                                                        const MethodConfig& policy,
                                                        const SplitOptions& options);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_EVALUATION_SPLITS_H_
