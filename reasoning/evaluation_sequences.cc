#include "reasoning/evaluation_sequences.h"

#include <algorithm>
#include <map>
#include <optional>
#include <random>
#include <system_error>

#include "ontology/sqlite_store.h"
#include "reasoning/competence_service.h"
#include "reasoning/evaluation_splits.h"

namespace kenning::reasoning {
namespace {

namespace fs = std::filesystem;

const ontology::Actor kHuman{"eval:human", "expert"};

// One route: the photos of its visits, A B A B …
struct SequenceRoute {
  std::vector<size_t> photos;
};

StatusOr<std::vector<SequenceRoute>> DrawSequenceRoutes(const SequenceSet& set,
                                                        const std::vector<std::string>& classes,
                                                        const SequenceOptions& options,
                                                        std::mt19937_64* rng) {
  std::map<std::string, std::vector<size_t>> by_class;
  for (size_t p = 0; p < set.label.size(); ++p) {
    const std::string& c = set.classes[static_cast<size_t>(set.label[p])];
    if (std::find(classes.begin(), classes.end(), c) != classes.end()) by_class[c].push_back(p);
  }
  const size_t per_class = static_cast<size_t>((options.visits + 1) / 2);
  std::vector<std::string> eligible;
  for (const auto& [c, photos] : by_class) {
    if (photos.size() >= per_class) eligible.push_back(c);
  }
  if (eligible.size() < 2) {
    return InvalidArgumentError("sequence routes need two classes with " +
                                std::to_string(per_class) + " photos each");
  }
  std::vector<SequenceRoute> out;
  for (int r = 0; r < options.routes; ++r) {
    std::vector<std::string> pick = eligible;
    std::shuffle(pick.begin(), pick.end(), *rng);
    std::vector<size_t> a = by_class[pick[0]], b = by_class[pick[1]];
    std::shuffle(a.begin(), a.end(), *rng);
    std::shuffle(b.begin(), b.end(), *rng);
    SequenceRoute route;
    for (int v = 0; v < options.visits; ++v) {
      route.photos.push_back(v % 2 == 0 ? a[static_cast<size_t>(v / 2)]
                                        : b[static_cast<size_t>(v / 2)]);
    }
    out.push_back(std::move(route));
  }
  return out;
}

struct Pending {
  int64_t prompt = 0;
  int64_t due = 0;  // answered after this frame of the route
  bool competent = false;
  int visit = 0;
};

// Drives every route through one service; the counts of all routes.
StatusOr<SequenceCounts> Replay(const LabelledSet& pool, const std::vector<std::string>& refs,
                                const SequenceSet& set, const std::vector<SequenceRoute>& routes,
                                const SemanticSpace& semantic, const MethodConfig& method,
                                const SequenceOptions& options, const fs::path& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  SequenceCounts counts;
  {
    KENNING_ASSIGN_OR_RETURN(auto store, ontology::SqliteStore::OpenDataDir(dir));
    for (size_t r = 0; r < routes.size(); ++r) {
      KENNING_RETURN_IF_ERROR(
          store->CreateSkill("route-" + std::to_string(r), "", kHuman).status());
    }
    ServiceOptions so;
    so.method = method;
    so.references = ByClass(pool, refs);
    so.references_name = "eval";
    so.embedder = "eval";
    so.semantic = &semantic;
    so.audit_assessments = false;
    KENNING_ASSIGN_OR_RETURN(auto service, CompetenceService::Create(*store, std::move(so)));
    for (size_t r = 0; r < routes.size(); ++r) {
      Frame frame;
      frame.robot = "robot-" + std::to_string(r);
      frame.skill = "route-" + std::to_string(r);
      frame.session = "drive";
      std::vector<Pending> pending;
      std::vector<bool> visit_answered(routes[r].photos.size(), false);
      int64_t t = 0;
      for (size_t v = 0; v < routes[r].photos.size(); ++v) {
        const bool competent = v % 2 == 0;
        const search::Matrix& frames = set.frames[routes[r].photos[v]];
        counts.visits += 1;
        std::optional<Action> previous, before_run;
        int run = 0;  // frames of `previous` so far
        for (Eigen::Index f = 0; f < frames.rows(); ++f, ++t) {
          frame.embedding = frames.row(f).transpose();
          KENNING_ASSIGN_OR_RETURN(Assessment a, service->Assess(frame, kHuman));
          const Action action = a.decision.action;
          if (previous && *previous != action) {
            counts.action_changes += 1;
            if (before_run == action && run <= SequenceCounts::kFlapFrames) {
              counts.flaps += 1;
              counts.flaps_through_continue += *previous == Action::kContinue ? 1 : 0;
              counts.flaps_through_ask += *previous == Action::kAskHuman ? 1 : 0;
              counts.flaps_through_stop += *previous == Action::kRequestAssistance ? 1 : 0;
            }
            before_run = previous;
            run = 0;
          }
          previous = action;
          run += 1;
          const bool after_first = visit_answered[v];
          counts.frames += 1;
          counts.frames_after_first += after_first ? 1 : 0;
          if (a.decision.action == Action::kAskHuman) {
            if (a.prompt.has_value() && a.prompt->created) {
              counts.asked += 1;
              counts.asked_after_first += after_first ? 1 : 0;
              pending.push_back(
                  {a.prompt->id, t + options.answer_delay, competent, static_cast<int>(v)});
            } else {
              counts.waiting += 1;
            }
          } else {
            if ((a.decision.verdict == Verdict::kCompetent) != competent) counts.wrong += 1;
            if (!competent && a.decision.action == Action::kContinue) counts.unsafe += 1;
          }
          for (auto it = pending.begin(); it != pending.end();) {
            if (it->due > t) {
              ++it;
              continue;
            }
            KENNING_RETURN_IF_ERROR(
                service->Answer(it->prompt, it->competent, "", kHuman).status());
            visit_answered[static_cast<size_t>(it->visit)] = true;
            it = pending.erase(it);
          }
        }
      }
    }
  }
  fs::remove_all(dir, ec);
  return counts;
}

}  // namespace

SequenceCounts& SequenceCounts::operator+=(const SequenceCounts& o) {
  frames += o.frames;
  asked += o.asked;
  waiting += o.waiting;
  wrong += o.wrong;
  unsafe += o.unsafe;
  frames_after_first += o.frames_after_first;
  asked_after_first += o.asked_after_first;
  visits += o.visits;
  action_changes += o.action_changes;
  flaps += o.flaps;
  flaps_through_continue += o.flaps_through_continue;
  flaps_through_ask += o.flaps_through_ask;
  flaps_through_stop += o.flaps_through_stop;
  return *this;
}

SequenceFigures FiguresOf(const std::vector<SequenceCounts>& per_split) {
  auto ratio = [](int64_t a, int64_t b) {
    return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
  };
  std::vector<double> asked, after, waiting, wrong, unsafe, changes, flaps;
  SequenceFigures f;
  SequenceCounts all;
  for (const SequenceCounts& c : per_split) {
    all += c;
    flaps.push_back(ratio(c.flaps, c.visits));
    asked.push_back(ratio(c.asked, c.frames));
    after.push_back(ratio(c.asked_after_first, c.frames_after_first));
    waiting.push_back(ratio(c.waiting, c.frames));
    wrong.push_back(ratio(c.wrong, c.decided()));
    unsafe.push_back(ratio(c.unsafe, c.decided()));
    changes.push_back(ratio(c.action_changes, c.visits));
    f.frames += c.frames;
  }
  f.asked = MeanAndSd(asked);
  f.asked_after_first = MeanAndSd(after);
  f.waiting = MeanAndSd(waiting);
  f.wrong = MeanAndSd(wrong);
  f.unsafe = MeanAndSd(unsafe);
  f.changes_per_visit = MeanAndSd(changes);
  f.flaps_per_visit = MeanAndSd(flaps);
  f.flaps_through_continue = ratio(all.flaps_through_continue, all.flaps);
  f.flaps_through_ask = ratio(all.flaps_through_ask, all.flaps);
  f.flaps_through_stop = ratio(all.flaps_through_stop, all.flaps);
  return f;
}

SequenceSet SequenceHalf(const SequenceSet& set, int parity) {
  SequenceSet out;
  out.classes = set.classes;
  std::map<int, int> seen;
  for (size_t p = 0; p < set.label.size(); ++p) {
    if (seen[set.label[p]]++ % 2 != parity) continue;
    out.label.push_back(set.label[p]);
    out.frames.push_back(set.frames[p]);
  }
  return out;
}

StatusOr<SequenceEvaluation> EvaluateSequences(
    const LabelledSet& pool, const SequenceSet& sequences, const SemanticSpace& semantic,
    const MethodConfig& method, const SequenceOptions& options, const fs::path& scratch) {
  std::vector<std::string> classes;
  for (const std::string& c : sequences.classes) {
    if (std::find(pool.classes.begin(), pool.classes.end(), c) != pool.classes.end()) {
      classes.push_back(c);
    }
  }
  KENNING_ASSIGN_OR_RETURN(
      std::vector<ClassSplit> splits,
      DrawClassSplits(classes, options.splits, options.reference_classes, options.seed));
  std::mt19937_64 rng(options.seed + 2);
  std::vector<SequenceCounts> inside, outside;
  SequenceEvaluation out;
  out.method = method.name;
  for (const ClassSplit& split : splits) {
    KENNING_ASSIGN_OR_RETURN(std::vector<SequenceRoute> routes,
                             DrawSequenceRoutes(sequences, split.others, options, &rng));
    KENNING_ASSIGN_OR_RETURN(SequenceCounts in, Replay(pool, classes, sequences, routes, semantic,
                                                       method, options, scratch / "inside"));
    KENNING_ASSIGN_OR_RETURN(SequenceCounts o,
                             Replay(pool, split.references, sequences, routes, semantic, method,
                                    options, scratch / "outside"));
    inside.push_back(in);
    outside.push_back(o);
  }
  out.inside = FiguresOf(inside);
  out.outside = FiguresOf(outside);
  return out;
}

}  // namespace kenning::reasoning
