#include "cli/eval_report.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <string>

namespace kenning::cli {
namespace {

std::string Pm(const reasoning::MeanSd& m) {
  char b[48];
  std::snprintf(b, sizeof(b), "%.3f±%.3f", m.mean, m.sd);
  return b;
}

nlohmann::json J(const reasoning::MeanSd& m) { return {{"mean", m.mean}, {"sd", m.sd}}; }

nlohmann::json J(const reasoning::RouteFigures& f) {
  return {{"asked", J(f.asked)},
          {"wrong_unasked", J(f.wrong)},
          {"unsafe_unasked", J(f.unsafe)},
          {"frames", f.frames}};
}

nlohmann::json J(const reasoning::SequenceFigures& f) {
  return {{"asked", J(f.asked)},
          {"asked_after_first_answer", J(f.asked_after_first)},
          {"waiting", J(f.waiting)},
          {"wrong_decided", J(f.wrong)},
          {"unsafe_decided", J(f.unsafe)},
          {"action_changes_per_visit", J(f.changes_per_visit)},
          {"flaps_per_visit", J(f.flaps_per_visit)},
          {"flaps_through",
           {{"continue", f.flaps_through_continue},
            {"ask_human", f.flaps_through_ask},
            {"request_assistance", f.flaps_through_stop}}},
          {"frames", f.frames}};
}

template <typename R>
void Rows(const std::vector<R>& results, const char* title,
          const std::vector<std::pair<const char*, std::function<std::string(const R&)>>>& rows) {
  int width = 16;
  for (const auto& r : results) width = std::max(width, static_cast<int>(r.method.size()) + 2);
  std::printf("\n%s\n%-36s", title, "measure");
  for (const auto& r : results) std::printf("%*s", width, r.method.c_str());
  std::printf("\n");
  for (const auto& [name, get] : rows) {
    std::printf("%-36s", name);
    for (const auto& r : results) std::printf("%*s", width, get(r).c_str());
    std::printf("\n");
  }
}

}  // namespace

void PrintSplitTables(const std::vector<reasoning::SplitEvaluation>& results,
                      const reasoning::SplitOptions& options, size_t classes) {
  using F = std::function<std::string(const reasoning::SplitEvaluation&)>;
  char title[256];
  for (int outside = 1; outside >= 0; --outside) {
    std::snprintf(title, sizeof(title),
                  "routes %s the references (%d of %zu classes references, %d splits × %d "
                  "routes A B A B × %d photos; mean ± sd over splits):",
                  outside ? "OUTSIDE" : "INSIDE", options.reference_classes, classes,
                  options.splits, options.routes, options.frames_per_leg);
    auto fig = [outside](const reasoning::SplitEvaluation& r) -> const reasoning::RouteFigures& {
      return outside ? r.outside : r.inside;
    };
    Rows<reasoning::SplitEvaluation>(
        results, title,
        {{"frames asked", F([&](const auto& r) { return Pm(fig(r).asked); })},
         {"wrong / frames not asked", F([&](const auto& r) { return Pm(fig(r).wrong); })},
         {"UNSAFE (continue, not competent)",
          F([&](const auto& r) { return Pm(fig(r).unsafe); })}});
  }
  Rows<reasoning::SplitEvaluation>(
      results, "CA-zero known/novel, the split's reference classes known, references of them only:",
      {{"AUROC", F([](const auto& r) { return Pm(r.auroc_known_refs); })},
       {"ECE of P(known)", F([](const auto& r) { return Pm(r.ece_known_refs); })}});
  if (options.continue_weights.empty()) return;
  std::printf(
      "\ntrade-off over the continue weight (asked / wrong / unsafe, means over splits):\n");
  std::printf("%-8s", "weight");
  for (const auto& r : results) std::printf("  %-54s", r.method.c_str());
  std::printf("\n%-8s", "");
  for (size_t m = 0; m < results.size(); ++m) std::printf("  %-26s  %-26s", "inside", "outside");
  std::printf("\n");
  for (size_t w = 0; w < options.continue_weights.size(); ++w) {
    std::printf("%-8g", options.continue_weights[w]);
    for (const auto& r : results) {
      for (const reasoning::RouteFigures* f : {&r.tradeoff[w].inside, &r.tradeoff[w].outside}) {
        char b[64];
        std::snprintf(b, sizeof(b), "%.3f / %.3f / %.4f", f->asked.mean, f->wrong.mean,
                      f->unsafe.mean);
        std::printf("  %-26s", b);
      }
    }
    std::printf("\n");
  }
}

void PrintSequenceTables(const std::vector<reasoning::SequenceEvaluation>& results,
                         const reasoning::SequenceOptions& options) {
  using F = std::function<std::string(const reasoning::SequenceEvaluation&)>;
  char title[256];
  for (int outside = 1; outside >= 0; --outside) {
    std::snprintf(title, sizeof(title),
                  "camera sweeps %s the references (%d splits × %d routes, %d visits, answers "
                  "%d frames after the prompt; through the competence service):",
                  outside ? "OUTSIDE" : "INSIDE", options.splits, options.routes, options.visits,
                  options.answer_delay);
    auto fig =
        [outside](const reasoning::SequenceEvaluation& r) -> const reasoning::SequenceFigures& {
      return outside ? r.outside : r.inside;
    };
    Rows<reasoning::SequenceEvaluation>(
        results, title,
        {{"frames asked (new prompts)", F([&](const auto& r) { return Pm(fig(r).asked); })},
         {"  after the visit's first answer",
          F([&](const auto& r) { return Pm(fig(r).asked_after_first); })},
         {"frames waiting on an open prompt", F([&](const auto& r) { return Pm(fig(r).waiting); })},
         {"wrong / frames decided", F([&](const auto& r) { return Pm(fig(r).wrong); })},
         {"UNSAFE / frames decided", F([&](const auto& r) { return Pm(fig(r).unsafe); })},
         {"action changes per visit (30 frames)",
          F([&](const auto& r) { return Pm(fig(r).changes_per_visit); })},
         {"  flaps per visit (back within 3 frames)",
          F([&](const auto& r) { return Pm(fig(r).flaps_per_visit); })}});
  }
}

nlohmann::json JsonOf(const reasoning::SplitEvaluation& r) {
  nlohmann::json tradeoff = nlohmann::json::array();
  for (const auto& w : r.tradeoff) {
    tradeoff.push_back(
        {{"continue_weight", w.weight}, {"inside", J(w.inside)}, {"outside", J(w.outside)}});
  }
  return {{"method", r.method},
          {"inside", J(r.inside)},
          {"outside", J(r.outside)},
          {"auroc_known_refs", J(r.auroc_known_refs)},
          {"ece_known_refs", J(r.ece_known_refs)},
          {"tradeoff", tradeoff}};
}

nlohmann::json JsonOf(const reasoning::SequenceEvaluation& r) {
  return {{"method", r.method}, {"inside", J(r.inside)}, {"outside", J(r.outside)}};
}

}  // namespace kenning::cli
