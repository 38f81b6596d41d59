#include "reasoning/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "reasoning/ca_expert.h"
#include "reasoning/ca_zero.h"
#include "reasoning/decision.h"
#include "reasoning/evaluation_routes.h"
#include "reasoning/memory.h"
#include "reasoning/metrics.h"

namespace kenning::reasoning {

StatusOr<MethodEvaluation> Evaluate(const EvalData& data, const MethodConfig& method,
                                    const EvalOptions& options) {
  MethodEvaluation out;
  out.method = method.name;
  KENNING_ASSIGN_OR_RETURN(out.calibration, CalibrateSpace(ByClass(data.references), method));
  const SpaceCalibration& cal = out.calibration;
  KENNING_ASSIGN_OR_RETURN(VisualSpace space, VisualSpace::Build(ByClass(data.references), method,
                                                                 cal.scale, cal.kernel_width));
  PreparedFrames q = Prepare(space, data.queries);
  std::mt19937_64 rng(options.seed);

  // 1. CA-zero known vs novel, when memory and queries share class names;
  // with references of the known classes only when the references name them.
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  std::set<std::string> query_classes(data.queries.classes.begin(), data.queries.classes.end());
  std::set<std::string> reference_classes(data.references.classes.begin(),
                                          data.references.classes.end());
  std::vector<std::string> shared;
  for (const std::string& c : data.memory.classes) {
    if (query_classes.count(c)) shared.push_back(c);
  }
  std::vector<double> aurocs, known_refs;
  out.zero_fpr95 = out.zero_ece = out.zero_auroc_known_refs = out.zero_ece_known_refs = kNan;
  if (shared.size() >= 2) {
    out.zero_fpr95 = out.zero_ece = 0;
    double ece_known_refs = 0;
    for (int s = 0; s < options.splits; ++s) {
      std::vector<std::string> classes = shared;
      std::shuffle(classes.begin(), classes.end(), rng);
      classes.resize(
          std::min<size_t>(classes.size() - 1, static_cast<size_t>(options.known_classes)));
      KENNING_ASSIGN_OR_RETURN(ZeroScores z, KnownVsNovel(space, cal.kernel_width, data.memory,
                                                          data.queries, q, method, classes));
      aurocs.push_back(z.auroc);
      out.zero_fpr95 += z.fpr95 / options.splits;
      out.zero_ece += z.ece / options.splits;
      std::vector<std::string> in_refs;
      for (const std::string& c : classes) {
        if (reference_classes.count(c)) in_refs.push_back(c);
      }
      if (in_refs.empty()) continue;
      KENNING_ASSIGN_OR_RETURN(VisualSpace known_space,
                               VisualSpace::Build(ByClass(data.references, in_refs), method,
                                                  cal.scale, cal.kernel_width));
      KENNING_ASSIGN_OR_RETURN(
          ZeroScores zk, KnownVsNovel(known_space, cal.kernel_width, data.memory, data.queries,
                                      Prepare(known_space, data.queries), method, classes));
      known_refs.push_back(zk.auroc);
      ece_known_refs += zk.ece;
    }
    if (!known_refs.empty()) {
      out.zero_auroc_known_refs = MeanAndSd(known_refs).mean;
      out.zero_ece_known_refs = ece_known_refs / static_cast<double>(known_refs.size());
    }
  }
  MeanSd auroc = aurocs.empty() ? MeanSd{kNan, kNan} : MeanAndSd(aurocs);
  out.zero_auroc = auroc.mean;
  out.zero_auroc_sd = auroc.sd;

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

  // 3. Route replay through the query classes.
  KENNING_ASSIGN_OR_RETURN(
      std::vector<RouteLegs> routes,
      DrawRoutes(data.queries, {}, options.routes, options.frames_per_leg, &rng));
  auto run_routes = [&](const MethodConfig& m, RouteCounts* pass1, RouteCounts* pass2) {
    RouteCounts total;
    for (const RouteLegs& legs : routes) {
      std::vector<RouteCounts> c = Drive(space, cal.kernel_width, q, m, legs);
      *pass1 += c[0];
      *pass1 += c[1];
      *pass2 += c[2];
      *pass2 += c[3];
    }
    total += *pass1;
    total += *pass2;
    return total;
  };
  RouteCounts pass1, pass2;
  RouteCounts at_method = run_routes(method, &pass1, &pass2);
  const double route_count = static_cast<double>(routes.size());
  out.asks_pass1 = static_cast<double>(pass1.asked) / route_count;
  out.asks_pass2 = static_cast<double>(pass2.asked) / route_count;
  out.wrong_unasked = RatesOf(at_method).wrong;
  out.unsafe_unasked = RatesOf(at_method).unsafe;
  for (double t : options.thresholds) {
    MethodConfig m = method;
    m.known_threshold = t;
    RouteCounts p1, p2;
    RouteRates r = RatesOf(run_routes(m, &p1, &p2));
    out.tradeoff.push_back({t, r.asked, r.wrong, r.unsafe});
  }
  return out;
}

}  // namespace kenning::reasoning
