#ifndef KENNING_REASONING_DECISION_H_
#define KENNING_REASONING_DECISION_H_

#include <string>

#include "reasoning/ca_expert.h"
#include "reasoning/ca_zero.h"

namespace kenning::reasoning {

enum class Action { kContinue, kAskHuman, kRequestAssistance };
const char* ActionName(Action a);

//! The combined verdict of CA-zero and CA-expert for one frame.
struct Decision {
  Action action = Action::kAskHuman;
  Verdict verdict = Verdict::kUnknown;
  double competence = 0;  //!< signed, in [−1, 1]
  std::string source;     //!< "memory", "expert", "timeout", or "none" (nobody knows: ask)
  //! A stop kept from the session's previous frame (HoldStop), whose own
  //! evidence is below the threshold but at least the hold's.
  bool held = false;
};

//! The decision rule, in order:
//! 1. Memory knows the place (P(known) ≥ threshold) and an applicable
//!    statement disagrees: the larger of P(known) and the statement's
//!    probability decides; a tie goes to incompetent (the safe side).
//! 2. Memory knows: its verdict (competent → continue, incompetent →
//!    request_assistance).
//! 3. A statement applies: its polarity, competence ±P(statement).
//! 4. Otherwise: unknown, ask_human.
Decision Decide(const CaZeroResult& zero, const ExpertResult& expert);

//! The stop a frame keeps when the one before it in its session was told
//! request_assistance and `decided` asks a human (MethodConfig::stop_hold):
//! request_assistance, `held`, from CA-zero when its deciding memory is not
//! competent with P(known) ≥ hold × known_threshold, else from CA-expert
//! when a not-competent statement has P ≥ hold × expert_threshold; else
//! `decided` as it is.
Decision HoldStop(const Decision& decided, const CaZeroResult& zero, const ExpertResult& expert,
                  double known_threshold, double expert_threshold, double hold);

//! The decision for a frame nobody knows whose prompt has waited past its
//! skill's timeout: the skill's fallback (`go_on`: continue, else
//! request_assistance), verdict unknown, CA-zero's competence, source
//! "timeout".
Decision Fallback(bool go_on, const CaZeroResult& zero);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_DECISION_H_
