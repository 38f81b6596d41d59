#include "reasoning/evaluation_splits.h"

#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "reasoning/ca_zero.h"
#include "reasoning/memory.h"

namespace kenning::reasoning {
namespace {

std::vector<int> ClassIndices(const LabelledSet& set, const std::vector<std::string>& names) {
  std::vector<int> out;
  for (size_t c = 0; c < set.classes.size(); ++c) {
    if (std::find(names.begin(), names.end(), set.classes[c]) != names.end()) {
      out.push_back(static_cast<int>(c));
    }
  }
  return out;
}

// A method's space over `envs`, calibrated on them, and the queries in it.
struct Space {
  SpaceCalibration cal;
  VisualSpace visual;
  PreparedFrames q;
};

StatusOr<Space> MakeSpace(const std::vector<EnvironmentImages>& envs, const MethodConfig& method,
                          const LabelledSet& queries) {
  KENNING_ASSIGN_OR_RETURN(SpaceCalibration cal, CalibrateSpace(envs, method));
  KENNING_ASSIGN_OR_RETURN(VisualSpace visual,
                           VisualSpace::Build(envs, method, cal.scale, cal.kernel_width));
  PreparedFrames q = Prepare(visual, queries);
  return Space{cal, std::move(visual), std::move(q)};
}

RouteCounts DriveAll(const Space& s, const MethodConfig& method,
                     const std::vector<RouteLegs>& routes) {
  RouteCounts total;
  for (const RouteLegs& legs : routes) {
    for (const RouteCounts& c : Drive(s.visual, s.cal.kernel_width, s.q, method, legs)) total += c;
  }
  return total;
}

}  // namespace

StatusOr<std::vector<ClassSplit>> DrawClassSplits(const std::vector<std::string>& classes,
                                                  int count, int reference_classes, uint64_t seed) {
  if (reference_classes < 1 || reference_classes + 2 > static_cast<int>(classes.size())) {
    return InvalidArgumentError(
        "--reference-classes " + std::to_string(reference_classes) + " of " +
        std::to_string(classes.size()) +
        " classes: give at least 1 and leave at least 2 classes for the routes");
  }
  std::mt19937_64 rng(seed);
  std::vector<ClassSplit> out;
  for (int s = 0; s < count; ++s) {
    std::vector<std::string> shuffled = classes;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    ClassSplit split;
    split.references.assign(shuffled.begin(), shuffled.begin() + reference_classes);
    split.others.assign(shuffled.begin() + reference_classes, shuffled.end());
    std::sort(split.references.begin(), split.references.end());
    std::sort(split.others.begin(), split.others.end());
    out.push_back(std::move(split));
  }
  return out;
}

LabelledSet HalfOf(const LabelledSet& set, int parity) {
  LabelledSet out;
  out.classes = set.classes;
  std::vector<Eigen::Index> rows;
  std::map<int, int> seen;
  for (size_t i = 0; i < set.label.size(); ++i) {
    if (seen[set.label[i]]++ % 2 == parity) rows.push_back(static_cast<Eigen::Index>(i));
  }
  out.x.resize(static_cast<Eigen::Index>(rows.size()), set.x.cols());
  for (size_t k = 0; k < rows.size(); ++k) {
    out.x.row(static_cast<Eigen::Index>(k)) = set.x.row(rows[k]);
    out.label.push_back(set.label[static_cast<size_t>(rows[k])]);
  }
  return out;
}

namespace {

// The splits of EvaluateSplits, each with its spaces (inside: every class a
// reference; outside: the split's reference classes) and its routes.
using SplitVisitor = std::function<Status(const ClassSplit&, const Space& inside,
                                          const Space& outside, const std::vector<RouteLegs>&)>;

Status ForEachSplit(const LabelledSet& pool, const LabelledSet& queries, const MethodConfig& method,
                    const SplitOptions& options, const SplitVisitor& visit) {
  std::set<std::string> pool_classes(pool.classes.begin(), pool.classes.end());
  std::vector<std::string> classes;
  for (const std::string& c : queries.classes) {
    if (pool_classes.count(c)) classes.push_back(c);
  }
  KENNING_ASSIGN_OR_RETURN(
      std::vector<ClassSplit> splits,
      DrawClassSplits(classes, options.splits, options.reference_classes, options.seed));
  KENNING_ASSIGN_OR_RETURN(Space inside, MakeSpace(ByClass(pool, classes), method, queries));
  std::mt19937_64 rng(options.seed + 1);
  for (const ClassSplit& split : splits) {
    KENNING_ASSIGN_OR_RETURN(Space outside,
                             MakeSpace(ByClass(pool, split.references), method, queries));
    KENNING_ASSIGN_OR_RETURN(std::vector<RouteLegs> routes,
                             DrawRoutes(queries, ClassIndices(queries, split.others),
                                        options.routes, options.frames_per_leg, &rng));
    KENNING_RETURN_IF_ERROR(visit(split, inside, outside, routes));
  }
  return Status::Ok();
}

// Drives `legs` as Drive does (even legs competent unless `swapped`),
// adding both labels' terms of every frame met with a non-empty memory.
void Gather(const Space& s, const MethodConfig& policy, const RouteLegs& legs, bool swapped,
            std::vector<KnownExample>* out) {
  Memory memory;
  int64_t next_id = 1;
  for (size_t leg = 0; leg < legs.size(); ++leg) {
    const bool competent = (leg % 2 == 0) != swapped;
    for (size_t idx : legs[leg]) {
      const search::Vector& g = s.q.g[idx];
      if (!memory.empty()) {
        const std::array<KnownTerms, 2> terms =
            KnownCalibrationTermsOf(memory, g, s.q.n[idx], s.q.d2[idx], s.cal.kernel_width,
                                    policy.known_calibration.competent_environments);
        out->push_back({terms[0], competent});
        out->push_back({terms[1], !competent});
      }
      const CaZeroResult zero =
          AssessCaZero(memory, g, s.q.n[idx], s.cal.kernel_width, policy, s.q.d2[idx]);
      if (Decide(zero, ExpertResult{}).action != Action::kAskHuman) continue;
      Experience e{next_id++, competent, ExperienceSource::kHuman, search::Vector()};
      memory = memory.WithFeatures(s.visual, e, g, s.q.n[idx]);
    }
  }
}

}  // namespace

StatusOr<SplitEvaluation> EvaluateSplits(const LabelledSet& pool, const LabelledSet& queries,
                                         const MethodConfig& method, const SplitOptions& options) {
  SplitEvaluation out;
  out.method = method.name;
  const size_t weights = options.continue_weights.size();
  std::vector<RouteCounts> in_counts, out_counts;
  std::vector<std::vector<RouteCounts>> in_weighted(weights), out_weighted(weights);
  std::vector<double> aurocs, eces;
  KENNING_RETURN_IF_ERROR(
      ForEachSplit(pool, queries, method, options,
                   [&](const ClassSplit& split, const Space& inside, const Space& outside,
                       const std::vector<RouteLegs>& routes) -> Status {
                     in_counts.push_back(DriveAll(inside, method, routes));
                     out_counts.push_back(DriveAll(outside, method, routes));
                     for (size_t w = 0; w < weights; ++w) {
                       MethodConfig m = method;
                       m.continue_weight = options.continue_weights[w];
                       in_weighted[w].push_back(DriveAll(inside, m, routes));
                       out_weighted[w].push_back(DriveAll(outside, m, routes));
                     }
                     KENNING_ASSIGN_OR_RETURN(
                         ZeroScores z, KnownVsNovel(outside.visual, outside.cal.kernel_width, pool,
                                                    queries, outside.q, method, split.references));
                     aurocs.push_back(z.auroc);
                     eces.push_back(z.ece);
                     return Status::Ok();
                   }));
  out.inside = FiguresOf(in_counts);
  out.outside = FiguresOf(out_counts);
  out.auroc_known_refs = MeanAndSd(aurocs);
  out.ece_known_refs = MeanAndSd(eces);
  for (size_t w = 0; w < weights; ++w) {
    out.tradeoff.push_back(
        {options.continue_weights[w], FiguresOf(in_weighted[w]), FiguresOf(out_weighted[w])});
  }
  return out;
}

StatusOr<std::vector<KnownExample>> GatherKnownExamples(const LabelledSet& pool,
                                                        const LabelledSet& queries,
                                                        const MethodConfig& policy,
                                                        const SplitOptions& options) {
  std::vector<KnownExample> out;
  KENNING_RETURN_IF_ERROR(ForEachSplit(
      pool, queries, policy, options,
      [&](const ClassSplit& split, const Space& inside, const Space& outside,
          const std::vector<RouteLegs>& routes) -> Status {
        const size_t first = out.size();
        for (const RouteLegs& legs : routes) {
          for (bool swapped : {false, true}) {
            Gather(outside, policy, legs, swapped, &out);
            Gather(inside, policy, legs, swapped, &out);
          }
        }
        if (options.known_novel_share <= 0) return Status::Ok();
        KENNING_ASSIGN_OR_RETURN(
            std::vector<KnownExample> novel,
            KnownVsNovelExamples(outside.visual, outside.cal.kernel_width, pool, queries, outside.q,
                                 policy, split.references));
        const double weight = options.known_novel_share * static_cast<double>(out.size() - first) /
                              static_cast<double>(std::max<size_t>(1, novel.size()));
        for (KnownExample& e : novel) e.weight = weight;
        out.insert(out.end(), novel.begin(), novel.end());
        return Status::Ok();
      }));
  return out;
}

}  // namespace kenning::reasoning
