#ifndef KENNING_REASONING_ANSWER_RECORDER_H_
#define KENNING_REASONING_ANSWER_RECORDER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "ontology/store.h"
#include "reasoning/model_publisher.h"
#include "reasoning/open_prompts.h"
#include "reasoning/propagation.h"
#include "reasoning/session_states.h"

namespace kenning::reasoning {

struct AnswerOutcome {
  ontology::FeedbackPrompt prompt;
  int64_t propagated = 0;  //!< observations labelled from this answer
};

struct RetractOutcome {
  ontology::FeedbackPrompt prompt;  //!< pending again
  bool competent = false;           //!< the answer taken back
  int64_t retracted = 0;            //!< experiences out of the memory
  int64_t rejoined = 0;             //!< propagated frames that joined the prompt again
};

//! Answers and their propagation: a human's answer labels the prompt's
//! frame and the frames that joined it, the memory learns them, and a
//! retraction takes them back (CompetenceService::Answer and ::Retract
//! state the contract).
//!
//! Thread-safety: Answer and Retract hold the publisher's writers' lock for
//! their whole length, so they serialise with each other and with every
//! other writer; the sessions and open prompts guard themselves.
class AnswerRecorder {
 public:
  //! Every argument must outlive the recorder; `embedder` names the vectors
  //! the propagated experiences are stored with.
  AnswerRecorder(ontology::Store& store, ModelPublisher& models, OpenPrompts& open,
                 SessionStates& sessions, std::string embedder)
      : store_(store),
        models_(models),
        open_(open),
        sessions_(sessions),
        embedder_(std::move(embedder)) {}

  StatusOr<AnswerOutcome> Answer(int64_t prompt_id, bool competent, const std::string& comment,
                                 const ontology::Actor& actor);
  StatusOr<RetractOutcome> Retract(int64_t prompt_id, const std::string& reason,
                                   const ontology::Actor& actor);

 private:
  // The experiences an answer to `p` makes of its observations, with
  // `answer` the prompt's frame and label; reads the sessions' endpoints.
  // `snap` gives the space, the kernel width and the method (threshold and
  // merge_fraction).
  std::vector<ontology::ExperienceDraft> PropagationDrafts(
      const ModelSnapshot& snap, const ontology::FeedbackPrompt& p, const Endpoint& answer,
      const std::vector<ontology::Observation>& observations) const;

  ontology::Store& store_;
  ModelPublisher& models_;
  OpenPrompts& open_;
  SessionStates& sessions_;
  const std::string embedder_;
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_ANSWER_RECORDER_H_
