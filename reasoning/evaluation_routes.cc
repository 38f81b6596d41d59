#include "reasoning/evaluation_routes.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <set>

#include "reasoning/ca_zero.h"
#include "reasoning/memory.h"
#include "reasoning/metrics.h"

namespace kenning::reasoning {

RouteCounts& RouteCounts::operator+=(const RouteCounts& o) {
  frames += o.frames;
  asked += o.asked;
  wrong += o.wrong;
  unsafe += o.unsafe;
  return *this;
}

void CountFrame(const Decision& d, bool competent, RouteCounts* counts) {
  counts->frames += 1;
  if (d.action == Action::kAskHuman) {
    counts->asked += 1;
    return;
  }
  if ((d.verdict == Verdict::kCompetent) != competent) counts->wrong += 1;
  if (!competent && d.action == Action::kContinue) counts->unsafe += 1;
}

RouteRates RatesOf(const RouteCounts& c) {
  RouteRates r;
  if (c.frames > 0) r.asked = static_cast<double>(c.asked) / static_cast<double>(c.frames);
  if (c.unasked() > 0) {
    r.wrong = static_cast<double>(c.wrong) / static_cast<double>(c.unasked());
    r.unsafe = static_cast<double>(c.unsafe) / static_cast<double>(c.unasked());
  }
  return r;
}

MeanSd MeanAndSd(const std::vector<double>& values) {
  MeanSd m;
  if (values.empty()) return m;
  const double n = static_cast<double>(values.size());
  m.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  for (double v : values) m.sd += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(m.sd / n);
  return m;
}

RouteFigures FiguresOf(const std::vector<RouteCounts>& per_split) {
  std::vector<double> asked, wrong, unsafe;
  RouteFigures f;
  for (const RouteCounts& c : per_split) {
    RouteRates r = RatesOf(c);
    asked.push_back(r.asked);
    wrong.push_back(r.wrong);
    unsafe.push_back(r.unsafe);
    f.frames += c.frames;
  }
  f.asked = MeanAndSd(asked);
  f.wrong = MeanAndSd(wrong);
  f.unsafe = MeanAndSd(unsafe);
  return f;
}

PreparedFrames Prepare(const VisualSpace& space, const LabelledSet& frames) {
  PreparedFrames q;
  for (Eigen::Index i = 0; i < frames.x.rows(); ++i) {
    search::Vector g = space.Features(search::Vector(frames.x.row(i).transpose()));
    VisualSpace::Distributions d = space.Distribute(g, true);
    // Memory keeps every experience's neighbourhood, whatever the method.
    if (d.neighbourhood.empty()) d.neighbourhood = space.Neighbourhood(g);
    q.v.push_back(std::move(d.relatedness));
    q.n.push_back(std::move(d.neighbourhood));
    q.d2.push_back(std::move(d.reference_d2));
    q.g.push_back(std::move(g));
  }
  return q;
}

namespace {

// The memory of KnownVsNovel: every row of `memory` of a known class,
// labelled competent.
StatusOr<Memory> KnownMemory(const VisualSpace& space, const LabelledSet& memory,
                             const std::set<std::string>& known) {
  std::vector<Experience> items;
  for (Eigen::Index i = 0; i < memory.x.rows(); ++i) {
    if (known.count(memory.classes[memory.label[i]]) == 0) continue;
    items.push_back(
        {i, true, ExperienceSource::kImported, search::Vector(memory.x.row(i).transpose())});
  }
  return Memory::Build(space, items);
}

}  // namespace

StatusOr<std::vector<KnownExample>> KnownVsNovelExamples(
    const VisualSpace& space, double kernel_width, const LabelledSet& memory,
    const LabelledSet& queries, const PreparedFrames& q, const MethodConfig& method,
    const std::vector<std::string>& known) {
  const std::set<std::string> known_set(known.begin(), known.end());
  KENNING_ASSIGN_OR_RETURN(Memory built, KnownMemory(space, memory, known_set));
  std::vector<KnownExample> out;
  if (built.empty()) return out;
  for (size_t i = 0; i < q.g.size(); ++i) {
    const std::array<KnownTerms, 2> terms =
        KnownCalibrationTermsOf(built, q.g[i], q.n[i], q.d2[i], kernel_width,
                                method.known_calibration.competent_environments);
    out.push_back({terms[0], known_set.count(queries.classes[queries.label[i]]) > 0});
  }
  return out;
}

StatusOr<ZeroScores> KnownVsNovel(const VisualSpace& space, double kernel_width,
                                  const LabelledSet& memory, const LabelledSet& queries,
                                  const PreparedFrames& q, const MethodConfig& method,
                                  const std::vector<std::string>& known) {
  const std::set<std::string> known_set(known.begin(), known.end());
  KENNING_ASSIGN_OR_RETURN(Memory built, KnownMemory(space, memory, known_set));
  std::vector<double> p;
  std::vector<bool> is_known;
  for (size_t i = 0; i < q.g.size(); ++i) {
    p.push_back(AssessCaZero(built, q.g[i], q.n[i], kernel_width, method, q.d2[i]).p_known);
    is_known.push_back(known_set.count(queries.classes[queries.label[i]]) > 0);
  }
  ZeroScores s;
  KENNING_ASSIGN_OR_RETURN(s.auroc, Auroc(p, is_known));
  KENNING_ASSIGN_OR_RETURN(s.fpr95, FprAtTpr(p, is_known));
  KENNING_ASSIGN_OR_RETURN(s.ece, ExpectedCalibrationError(p, is_known));
  return s;
}

std::vector<RouteCounts> Drive(const VisualSpace& space, double kernel_width,
                               const PreparedFrames& q, const MethodConfig& method,
                               const RouteLegs& legs) {
  std::vector<RouteCounts> counts(legs.size());
  Memory memory;
  int64_t next_id = 1;
  std::optional<Action> previous;  // a route is one session (MethodConfig::stop_hold)
  for (size_t leg = 0; leg < legs.size(); ++leg) {
    const bool competent = leg % 2 == 0;
    for (size_t idx : legs[leg]) {
      CaZeroResult zero = AssessCaZero(memory, q.g[idx], q.n[idx], kernel_width, method, q.d2[idx]);
      Decision d = Decide(zero, ExpertResult{});
      if (previous == Action::kRequestAssistance) {
        d = HoldStop(d, zero, ExpertResult{}, StopThreshold(method), method.expert_threshold,
                     method.stop_hold);
      }
      previous = d.action;
      CountFrame(d, competent, &counts[leg]);
      if (d.action == Action::kAskHuman) {
        Experience e{next_id++, competent, ExperienceSource::kHuman, search::Vector()};
        memory = memory.WithFeatures(space, e, q.g[idx], q.n[idx]);
      }
    }
  }
  return counts;
}

StatusOr<std::vector<RouteLegs>> DrawRoutes(const LabelledSet& frames,
                                            const std::vector<int>& classes, int routes,
                                            int per_leg, std::mt19937_64* rng) {
  const size_t n = static_cast<size_t>(per_leg);
  std::vector<std::vector<size_t>> by_class(frames.classes.size());
  for (size_t i = 0; i < frames.label.size(); ++i) by_class[frames.label[i]].push_back(i);
  std::vector<size_t> allowed;
  for (size_t c = 0; c < by_class.size(); ++c) {
    const bool listed = classes.empty() || std::find(classes.begin(), classes.end(),
                                                     static_cast<int>(c)) != classes.end();
    if (listed && by_class[c].size() >= 2 * n) allowed.push_back(c);
  }
  if (allowed.size() < 2) {
    return InvalidArgumentError("route replay needs two query classes with " +
                                std::to_string(2 * n) + " frames each");
  }
  std::vector<RouteLegs> out;
  for (int r = 0; r < routes; ++r) {
    std::vector<size_t> eligible = allowed;  // in class order before each draw
    std::shuffle(eligible.begin(), eligible.end(), *rng);
    std::vector<size_t> a = by_class[eligible[0]], b = by_class[eligible[1]];
    std::shuffle(a.begin(), a.end(), *rng);
    std::shuffle(b.begin(), b.end(), *rng);
    out.push_back({{a.begin(), a.begin() + n},
                   {b.begin(), b.begin() + n},
                   {a.begin() + n, a.begin() + 2 * n},
                   {b.begin() + n, b.begin() + 2 * n}});
  }
  return out;
}

std::vector<EnvironmentImages> ByClass(const LabelledSet& set,
                                       const std::vector<std::string>& only) {
  std::vector<EnvironmentImages> envs;
  for (size_t c = 0; c < set.classes.size(); ++c) {
    if (!only.empty() && std::find(only.begin(), only.end(), set.classes[c]) == only.end()) {
      continue;
    }
    std::vector<Eigen::Index> rows;
    for (size_t i = 0; i < set.label.size(); ++i) {
      if (set.label[i] == static_cast<int>(c)) rows.push_back(static_cast<Eigen::Index>(i));
    }
    EnvironmentImages env;
    env.name = set.classes[c];
    env.embeddings.resize(static_cast<Eigen::Index>(rows.size()), set.x.cols());
    for (size_t k = 0; k < rows.size(); ++k)
      env.embeddings.row(static_cast<Eigen::Index>(k)) = set.x.row(rows[k]);
    envs.push_back(std::move(env));
  }
  return envs;
}

}  // namespace kenning::reasoning
