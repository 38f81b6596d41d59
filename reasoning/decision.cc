#include "reasoning/decision.h"

namespace kenning::reasoning {

const char* ActionName(Action a) {
  switch (a) {
    case Action::kContinue: return "continue";
    case Action::kAskHuman: return "ask_human";
    case Action::kRequestAssistance: return "request_assistance";
  }
  return "ask_human";
}

namespace {

Decision FromVerdict(bool competent, double p, const char* source) {
  Decision d;
  d.verdict = competent ? Verdict::kCompetent : Verdict::kIncompetent;
  d.action = competent ? Action::kContinue : Action::kRequestAssistance;
  d.competence = competent ? p : -p;
  d.source = source;
  return d;
}

}  // namespace

Decision Decide(const CaZeroResult& zero, const ExpertResult& expert) {
  const bool known = zero.verdict != Verdict::kUnknown;
  const double expert_p = expert.competent ? expert.p_competent : expert.p_incompetent;
  if (known) {
    const bool memory_competent = zero.verdict == Verdict::kCompetent;
    if (expert.applies && expert.competent != memory_competent) {
      if (expert_p > zero.p_known) return FromVerdict(expert.competent, expert_p, "expert");
      if (expert_p == zero.p_known) return FromVerdict(false, expert_p, "expert");
    }
    Decision d = FromVerdict(memory_competent, zero.p_known, "memory");
    d.competence = zero.competence;
    return d;
  }
  if (expert.applies) return FromVerdict(expert.competent, expert_p, "expert");
  Decision d;
  d.competence = zero.competence;
  d.source = "none";
  return d;
}

Decision HoldStop(const Decision& decided, const CaZeroResult& zero, const ExpertResult& expert,
                  double known_threshold, double expert_threshold, double hold) {
  if (decided.action != Action::kAskHuman || hold <= 0) return decided;
  Decision d;
  if (zero.label < 0 && zero.p_known >= hold * known_threshold) {
    d = FromVerdict(false, zero.p_known, "memory");
  } else if (expert.has_statements && expert.p_incompetent >= hold * expert_threshold) {
    d = FromVerdict(false, expert.p_incompetent, "expert");
  } else {
    return decided;
  }
  d.held = true;
  return d;
}

Decision Fallback(bool go_on, const CaZeroResult& zero) {
  Decision d;
  d.action = go_on ? Action::kContinue : Action::kRequestAssistance;
  d.competence = zero.competence;
  d.source = "timeout";
  return d;
}

}  // namespace kenning::reasoning
