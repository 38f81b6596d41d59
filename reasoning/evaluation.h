#ifndef KENNING_REASONING_EVALUATION_H_
#define KENNING_REASONING_EVALUATION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "reasoning/method.h"
#include "reasoning/visual_space.h"
#include "search/types.h"

namespace kenning::reasoning {

//! Embeddings with a class per row.
struct LabelledSet {
  std::vector<std::string> classes;  //!< class names; labels index them
  search::Matrix x;                  //!< n × d raw embeddings
  std::vector<int> label;            //!< n
};

//! Everything `kenning eval` measures on. References stand for the world's
//! environments (the paper's MIT Places); memory images are what a robot
//! was told about; queries are new frames, never reference images.
struct EvalData {
  LabelledSet references;
  LabelledSet memory;   //!< CA-zero memory pool (known classes drawn from it)
  LabelledSet queries;  //!< held-out frames (classes named as in memory for known/novel)
  //! Phrase embeddings of the reference class names, E × D, two forms: the
  //! mean of raw word vectors (paper) and of unit word vectors (cosine).
  search::Matrix env_words_raw, env_words_unit;
  //! The statement's concept ("nature"), both forms, and the query classes
  //! that truly fall under it.
  search::Vector concept_raw, concept_unit;
  std::string statement = "not competent in nature";
  std::vector<std::string> statement_classes;
};

struct EvalOptions {
  int splits = 10;        //!< CA-zero known/novel splits
  int known_classes = 8;  //!< classes in memory per split
  int routes = 40;        //!< route replays
  int frames_per_leg = 15;
  uint64_t seed = 1;
  std::vector<double> thresholds = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
};

struct ThresholdPoint {
  double threshold = 0;
  double ask_rate = 0;     //!< asks / all frames
  double wrong_rate = 0;   //!< wrong verdicts / frames not asked
  double unsafe_rate = 0;  //!< `continue` where not competent / frames not asked
};

struct MethodEvaluation {
  std::string method;
  SpaceCalibration calibration;
  // 1. CA-zero known vs novel (means over splits); NaN when memory and
  // queries share fewer than two class names.
  double zero_auroc = 0, zero_auroc_sd = 0, zero_fpr95 = 0, zero_ece = 0;
  //! The same AUROC and ECE when the references hold the known classes only,
  //! so the novel classes are unseen by every part of the method; NaN when
  //! the references name none of the memory's classes.
  double zero_auroc_known_refs = 0, zero_ece_known_refs = 0;
  // 2. CA-expert.
  double expert_auroc = 0;
  double expert_explained_in_class =
      0;  //!< share of positive queries explained by a positive class
  // 3. Route replay at the method's threshold (means over routes).
  double asks_pass1 = 0, asks_pass2 = 0;  //!< per route, of 2 × frames_per_leg frames each
  double wrong_unasked = 0;               //!< wrong verdicts / frames not asked
  double unsafe_unasked = 0;              //!< unsafe `continue` / frames not asked
  std::vector<ThresholdPoint> tradeoff;
};

//! Runs the three evaluations for one method. Deterministic for a seed.
//! References, memory and queries may name their classes independently:
//! the known/novel splits draw from the class names memory and queries
//! share, and routes go through the queries' classes.
StatusOr<MethodEvaluation> Evaluate(const EvalData& data, const MethodConfig& method,
                                    const EvalOptions& options);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_EVALUATION_H_
