#ifndef KENNING_REASONING_STATEMENT_PREVIEW_H_
#define KENNING_REASONING_STATEMENT_PREVIEW_H_

#include <cstdint>
#include <string>
#include <vector>

#include "reasoning/ca_expert.h"
#include "reasoning/reference_frames.h"

namespace kenning::reasoning {

//! One reference environment in a statement's preview.
struct EnvironmentPreview {
  //! For a frame that looks exactly like the environment (v_e = 1, or all
  //! its membership there): visual × semantic, the graph path.
  ExpertEvidence evidence;
  int64_t images = 0;  //!< the environment's reference images
  //! Of them, those the statement alone would act on (P ≥ the threshold):
  //! `request_assistance` for "not competent", `continue` for "competent".
  int64_t acted_on = 0;
};

//! What a statement not yet saved would do.
struct StatementPreview {
  std::vector<EnvironmentPreview> environments;  //!< by evidence.p, best first
  double threshold = 0;                          //!< the method's expert_threshold
  std::string action;                            //!< "request_assistance" or "continue"
  int64_t acted_on = 0;                          //!< over every environment
  int64_t images = 0;
};

//! Scores `statement` on every reference image seen as a frame (`frames`,
//! leave-one-out) with `model`'s rule (a model holding that one statement).
StatementPreview PreviewStatement(const ExpertModel& model, const ExpertStatement& statement,
                                  const ReferenceFrames& frames);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_STATEMENT_PREVIEW_H_
