#include "reasoning/evaluation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "reasoning/ca_expert.h"
#include "reasoning/ca_zero.h"
#include "reasoning/decision.h"
#include "reasoning/memory.h"
#include "reasoning/metrics.h"

namespace kenning {
namespace {

// The set's images grouped by class; only the classes in `only` when given.
std::vector<EnvironmentImages> ByClass(const LabelledSet& set,
                                       const std::vector<std::string>& only = {}) {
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

// Query features and environment distributions, computed once per method.
struct PreparedQueries {
  std::vector<Vector> g;
  std::vector<std::vector<double>> v;  // CA-expert's visual relatedness
  std::vector<std::vector<double>> n;  // CA-zero's neighbourhood
  std::vector<int> label;              // index into references.classes, -1 when absent
};

PreparedQueries Prepare(const VisualSpace& space, const EvalData& data) {
  PreparedQueries q;
  std::map<std::string, int> ref_index;
  for (size_t c = 0; c < data.references.classes.size(); ++c)
    ref_index[data.references.classes[c]] = static_cast<int>(c);
  for (Eigen::Index i = 0; i < data.queries.x.rows(); ++i) {
    Vector g = space.Features(Vector(data.queries.x.row(i).transpose()));
    VisualSpace::Distributions d = space.Distribute(g, true);
    // Memory keeps every experience's neighbourhood, whatever the method.
    if (d.neighbourhood.empty()) d.neighbourhood = space.Neighbourhood(g);
    q.v.push_back(std::move(d.relatedness));
    q.n.push_back(std::move(d.neighbourhood));
    q.g.push_back(std::move(g));
    auto it = ref_index.find(data.queries.classes[data.queries.label[i]]);
    q.label.push_back(it == ref_index.end() ? -1 : it->second);
  }
  return q;
}

struct ZeroScores {
  double auroc = 0, fpr95 = 0, ece = 0;
};

StatusOr<ZeroScores> KnownVsNovel(const VisualSpace& space, const SpaceCalibration& cal,
                                  const EvalData& data, const PreparedQueries& q,
                                  const MethodConfig& method,
                                  const std::vector<std::string>& known) {
  std::set<std::string> known_set(known.begin(), known.end());
  std::vector<Experience> items;
  for (Eigen::Index i = 0; i < data.memory.x.rows(); ++i) {
    if (known_set.count(data.memory.classes[data.memory.label[i]]) == 0) continue;
    items.push_back(
        {i, true, ExperienceSource::kImported, Vector(data.memory.x.row(i).transpose())});
  }
  KENNING_ASSIGN_OR_RETURN(Memory memory, Memory::Build(space, items));
  std::vector<double> p;
  std::vector<bool> is_known;
  for (size_t i = 0; i < q.g.size(); ++i) {
    p.push_back(AssessCaZero(memory, q.g[i], q.n[i], cal.kernel_width, method).p_known);
    is_known.push_back(known_set.count(data.queries.classes[data.queries.label[i]]) > 0);
  }
  ZeroScores s;
  KENNING_ASSIGN_OR_RETURN(s.auroc, Auroc(p, is_known));
  KENNING_ASSIGN_OR_RETURN(s.fpr95, FprAtTpr(p, is_known));
  KENNING_ASSIGN_OR_RETURN(s.ece, ExpectedCalibrationError(p, is_known));
  return s;
}

struct RouteCounts {
  double asks_pass1 = 0, asks_pass2 = 0, wrong = 0, unasked = 0;
};

// One drive A (competent) then B (not), twice, with new frames the second
// time; a simulated human answers every ask with the truth at once.
RouteCounts Drive(const VisualSpace& space, const SpaceCalibration& cal, const PreparedQueries& q,
                  const MethodConfig& method, const std::vector<std::vector<size_t>>& legs) {
  RouteCounts c;
  Memory memory;
  int64_t next_id = 1;
  for (size_t leg = 0; leg < legs.size(); ++leg) {
    const bool competent = leg % 2 == 0;
    for (size_t idx : legs[leg]) {
      CaZeroResult zero = AssessCaZero(memory, q.g[idx], q.n[idx], cal.kernel_width, method);
      Decision d = Decide(zero, ExpertResult{});
      if (d.action == Action::kAskHuman) {
        (leg < 2 ? c.asks_pass1 : c.asks_pass2) += 1;
        Experience e{next_id++, competent, ExperienceSource::kHuman, Vector()};
        memory = memory.WithFeatures(space, e, q.g[idx], q.n[idx]);
        continue;
      }
      c.unasked += 1;
      if ((d.verdict == Verdict::kCompetent) != competent) c.wrong += 1;
    }
  }
  return c;
}

}  // namespace

StatusOr<MethodEvaluation> Evaluate(const EvalData& data, const MethodConfig& method,
                                    const EvalOptions& options) {
  MethodEvaluation out;
  out.method = method.name;
  KENNING_ASSIGN_OR_RETURN(out.calibration, CalibrateSpace(ByClass(data.references), method));
  const SpaceCalibration& cal = out.calibration;
  KENNING_ASSIGN_OR_RETURN(VisualSpace space, VisualSpace::Build(ByClass(data.references), method,
                                                                 cal.scale, cal.kernel_width));
  PreparedQueries q = Prepare(space, data);
  std::mt19937_64 rng(options.seed);

  // 1. CA-zero known vs novel.
  std::vector<double> aurocs;
  for (int s = 0; s < options.splits; ++s) {
    std::vector<std::string> classes = data.memory.classes;
    std::shuffle(classes.begin(), classes.end(), rng);
    classes.resize(std::min<size_t>(classes.size(), static_cast<size_t>(options.known_classes)));
    KENNING_ASSIGN_OR_RETURN(ZeroScores z, KnownVsNovel(space, cal, data, q, method, classes));
    KENNING_ASSIGN_OR_RETURN(
        VisualSpace known_space,
        VisualSpace::Build(ByClass(data.references, classes), method, cal.scale, cal.kernel_width));
    KENNING_ASSIGN_OR_RETURN(
        ZeroScores zk,
        KnownVsNovel(known_space, cal, data, Prepare(known_space, data), method, classes));
    out.zero_auroc_known_refs += zk.auroc / options.splits;
    aurocs.push_back(z.auroc);
    out.zero_fpr95 += z.fpr95 / options.splits;
    out.zero_ece += z.ece / options.splits;
  }
  out.zero_auroc =
      std::accumulate(aurocs.begin(), aurocs.end(), 0.0) / static_cast<double>(aurocs.size());
  for (double a : aurocs) out.zero_auroc_sd += (a - out.zero_auroc) * (a - out.zero_auroc);
  out.zero_auroc_sd = std::sqrt(out.zero_auroc_sd / static_cast<double>(aurocs.size()));

  // 2. CA-expert on one statement.
  const bool cosine = method.semantic == SemanticRelatedness::kCosine;
  ExpertStatement st;
  st.id = 1;
  st.text = data.statement;
  st.concept_vector = cosine ? data.concept_unit : data.concept_raw;
  KENNING_ASSIGN_OR_RETURN(ExpertModel expert,
                           ExpertModel::Build(cosine ? data.env_words_unit : data.env_words_raw,
                                              space.names(), {st}, method));
  std::set<std::string> under(data.statement_classes.begin(), data.statement_classes.end());
  std::vector<double> p_inc;
  std::vector<bool> positive;
  double explained = 0, positives = 0;
  for (size_t i = 0; i < q.g.size(); ++i) {
    ExpertResult r = expert.Assess(q.v[i]);
    p_inc.push_back(r.p_incompetent);
    bool pos = under.count(data.queries.classes[data.queries.label[i]]) > 0;
    positive.push_back(pos);
    if (pos) {
      positives += 1;
      if (under.count(r.explanation.environment) > 0) explained += 1;
    }
  }
  KENNING_ASSIGN_OR_RETURN(out.expert_auroc, Auroc(p_inc, positive));
  out.expert_explained_in_class = positives > 0 ? explained / positives : 0;

  // 3. Route replay.
  std::vector<std::vector<size_t>> by_class(data.references.classes.size());
  for (size_t i = 0; i < q.label.size(); ++i) {
    if (q.label[i] >= 0) by_class[q.label[i]].push_back(i);
  }
  std::vector<std::vector<std::vector<size_t>>> routes;
  const size_t n = static_cast<size_t>(options.frames_per_leg);
  for (int r = 0; r < options.routes; ++r) {
    std::vector<size_t> eligible;
    for (size_t c = 0; c < by_class.size(); ++c) {
      if (by_class[c].size() >= 2 * n) eligible.push_back(c);
    }
    if (eligible.size() < 2)
      return InvalidArgumentError("route replay needs two query classes with " +
                                  std::to_string(2 * n) + " frames each");
    std::shuffle(eligible.begin(), eligible.end(), rng);
    std::vector<size_t> a = by_class[eligible[0]], b = by_class[eligible[1]];
    std::shuffle(a.begin(), a.end(), rng);
    std::shuffle(b.begin(), b.end(), rng);
    routes.push_back({{a.begin(), a.begin() + n},
                      {b.begin(), b.begin() + n},
                      {a.begin() + n, a.begin() + 2 * n},
                      {b.begin() + n, b.begin() + 2 * n}});
  }
  auto run_routes = [&](const MethodConfig& m) {
    RouteCounts total;
    for (const auto& legs : routes) {
      RouteCounts c = Drive(space, cal, q, m, legs);
      total.asks_pass1 += c.asks_pass1;
      total.asks_pass2 += c.asks_pass2;
      total.wrong += c.wrong;
      total.unasked += c.unasked;
    }
    return total;
  };
  RouteCounts at_method = run_routes(method);
  out.asks_pass1 = at_method.asks_pass1 / static_cast<double>(routes.size());
  out.asks_pass2 = at_method.asks_pass2 / static_cast<double>(routes.size());
  out.wrong_unasked = at_method.unasked > 0 ? at_method.wrong / at_method.unasked : 0;
  for (double t : options.thresholds) {
    MethodConfig m = method;
    m.known_threshold = t;
    RouteCounts c = run_routes(m);
    double frames = static_cast<double>(routes.size() * 4 * n);
    out.tradeoff.push_back(
        {t, (c.asks_pass1 + c.asks_pass2) / frames, c.unasked > 0 ? c.wrong / c.unasked : 0});
  }
  return out;
}

}  // namespace kenning
