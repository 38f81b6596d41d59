#include "reasoning/ca_expert.h"

#include <algorithm>
#include <cmath>

#include "search/normalization.h"

namespace kenning::reasoning {
namespace {

// The word space's scale (mean pairwise distance of the environment names);
// 1 when it has none (fewer than two names, or all identical).
double WordScale(const search::Matrix& x) {
  if (x.rows() < 2) return 1.0;
  StatusOr<search::MeanDistanceEstimate> m = search::MeanPairwiseDistance(x);
  return m.ok() && m->mean > 0 ? m->mean : 1.0;
}

}  // namespace

StatusOr<ExpertModel> ExpertModel::Build(const search::Matrix& environment_vectors,
                                         const std::vector<std::string>& environment_names,
                                         std::vector<ExpertStatement> statements,
                                         const MethodConfig& method) {
  if (environment_vectors.rows() != static_cast<Eigen::Index>(environment_names.size())) {
    return InvalidArgumentError("got " + std::to_string(environment_vectors.rows()) +
                                " environment vectors for " +
                                std::to_string(environment_names.size()) + " environments");
  }
  ExpertModel m;
  m.method_ = method;
  m.env_vectors_ = environment_vectors;
  m.env_names_ = environment_names;
  m.scale_ = WordScale(environment_vectors);
  for (const auto& s : statements) {
    if (s.concept_vector.size() != environment_vectors.cols()) {
      return InvalidArgumentError("statement '" + s.text + "' has a concept vector of dimension " +
                                  std::to_string(s.concept_vector.size()) + ", expected " +
                                  std::to_string(environment_vectors.cols()));
    }
  }
  m.statements_ = std::move(statements);
  for (const auto& s : m.statements_) {
    m.semantic_.push_back(m.RelatednessFor(s));
    m.sets_.push_back(!s.graph.empty() ||
                      (Calibrates(method) && s.concept_vector.squaredNorm() > 0));
  }
  return m;
}

std::vector<double> ExpertModel::SemanticRelatedness(const search::Vector& c) const {
  std::vector<double> s(env_names_.size(), 0.0);
  if (c.squaredNorm() == 0) return s;  // a concept known only through the graph
  for (size_t e = 0; e < env_names_.size(); ++e) {
    search::Vector ev = env_vectors_.row(static_cast<Eigen::Index>(e)).transpose();
    if (method_.semantic == SemanticRelatedness::kEuclideanKernel) {
      double d = (c - ev).norm() / scale_;
      s[e] = std::exp(-d * d);
    } else {
      double den = static_cast<double>(c.norm()) * ev.norm();
      s[e] = den > 0 ? std::max(0.0, static_cast<double>(c.dot(ev)) / den) : 0.0;
    }
  }
  return s;
}

std::vector<double> StandardisedSimilarity(const std::vector<double>& s) {
  std::vector<double> z(s.size(), 0.0);
  if (s.empty()) return z;
  double mean = 0, square = 0;
  for (double x : s) mean += x;
  mean /= static_cast<double>(s.size());
  for (double x : s) square += (x - mean) * (x - mean);
  const double sd = std::sqrt(square / static_cast<double>(s.size()));
  if (!(sd > 0)) return z;
  for (size_t e = 0; e < s.size(); ++e) z[e] = (s[e] - mean) / sd;
  return z;
}

// The cosine above which two phrase vectors are taken for the same words.
constexpr double kSameWord = 1.0 - 1e-6;

bool Calibrates(const MethodConfig& method) {
  return method.word_calibration.enabled && method.fit_share_width;
}

double CalibratedWordWeight(const WordCalibration& c, double z, double s) {
  return 1.0 / (1.0 + std::exp(-(c.z_slope * z + c.cosine_slope * s + c.intercept)));
}

std::vector<double> ExpertModel::RelatednessFor(const ExpertStatement& st) const {
  std::vector<double> s = SemanticRelatedness(st.concept_vector);
  if (st.graph.empty() && Calibrates(method_) && st.concept_vector.squaredNorm() > 0) {
    // Calibrated: the probability that each environment falls under the
    // concept, from how similar their names are and how much it stands out.
    // A concept whose vector is an environment's own (the statement names
    // it: "not competent in forest") is that environment, whatever the
    // others' names: with few environments it could not stand out enough.
    const std::vector<double> z = StandardisedSimilarity(s);
    for (size_t e = 0; e < s.size(); ++e) {
      s[e] = s[e] >= kSameWord ? 1.0 : CalibratedWordWeight(method_.word_calibration, z[e], s[e]);
    }
    return s;
  }
  // The graph's statement about an environment replaces the word similarity
  // (see CompetenceService::Compile: once it places any environment under the
  // concept, it speaks for every environment).
  for (const auto& [e, rel] : st.graph) {
    if (e < s.size()) s[e] = rel.first;
  }
  return s;
}

namespace {

ExpertEvidence MakeEvidence(const ExpertStatement& st, const std::string& env, double visual,
                            double semantic) {
  ExpertEvidence ev;
  ev.statement_id = st.id;
  ev.statement = st.text;
  ev.competent = st.competent;
  ev.environment = env;
  ev.visual = visual;
  ev.semantic = semantic;
  ev.p = visual * semantic;
  return ev;
}

bool Better(const ExpertEvidence& a, const ExpertEvidence& b) { return a.p > b.p; }

}  // namespace

bool ExpertModel::Sums(size_t k, const std::vector<double>& membership) const {
  return sets_[k] && membership.size() == env_names_.size();
}

ExpertEvidence ExpertModel::Evidence(size_t k, size_t arg, const std::vector<double>& v,
                                     const std::vector<double>& membership) const {
  const ExpertStatement& st = statements_[k];
  const std::vector<double>& w = semantic_[k];
  if (!Sums(k, membership)) {
    ExpertEvidence ev = MakeEvidence(st, env_names_[arg], v[arg], w[arg]);
    if (auto it = st.graph.find(arg); it != st.graph.end() && it->second.first >= ev.semantic) {
      ev.path = it->second.second;
    }
    return ev;
  }
  // A set of environments: p = Σ m_e w_e = (Σ_{w_e>0} m_e) × (p / Σ_{w_e>0} m_e).
  double p = 0, inside = 0;
  size_t top = 0;
  for (size_t e = 0; e < env_names_.size(); ++e) {
    p += membership[e] * w[e];
    if (w[e] > 0) inside += membership[e];
    if (membership[e] * w[e] > membership[top] * w[top]) top = e;
  }
  p = std::min(p, 1.0);
  ExpertEvidence ev = MakeEvidence(st, env_names_[top], inside, inside > 0 ? p / inside : 0.0);
  ev.p = p;
  ev.rule = "sum";
  if (auto it = st.graph.find(top); it != st.graph.end()) ev.path = it->second.second;
  std::vector<size_t> order;
  for (size_t e = 0; e < env_names_.size(); ++e) {
    if (membership[e] * w[e] > 1e-3) order.push_back(e);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return membership[a] * w[a] > membership[b] * w[b]; });
  for (size_t e : order) ev.terms.push_back({env_names_[e], membership[e], w[e]});
  return ev;
}

ExpertResult ExpertModel::Assess(const std::vector<double>& v, size_t alternatives,
                                 const std::vector<double>& membership) const {
  ExpertResult r;
  r.has_statements = !statements_.empty();
  if (statements_.empty()) return r;
  // Each statement's best environment, as numbers; evidence (strings) is made
  // only for the explanation and the alternatives.
  struct Best {
    double p;
    size_t statement, environment;
  };
  thread_local std::vector<Best> best;
  best.clear();
  for (size_t k = 0; k < statements_.size(); ++k) {
    size_t arg = 0;
    double top = -1;
    for (size_t e = 0; e < env_names_.size() && e < v.size(); ++e) {
      double p = v[e] * semantic_[k][e];
      if (p > top) {
        top = p;
        arg = e;
      }
    }
    double p = v[arg] * semantic_[k][arg];
    // A concept the knowledge graph defines is a set of environments (with
    // weights), and the membership share is a distribution over
    // environments, so the frame's probability of being in the set is the
    // sum over its members; calibrated word weights are read the same way.
    if (Sums(k, membership)) {
      p = 0;
      for (size_t e = 0; e < env_names_.size(); ++e) p += membership[e] * semantic_[k][e];
      p = std::min(p, 1.0);
    }
    if (statements_[k].competent) {
      r.p_competent = std::max(r.p_competent, p);
    } else {
      r.p_incompetent = std::max(r.p_incompetent, p);
    }
    best.push_back({p, k, arg});
  }
  std::stable_sort(best.begin(), best.end(),
                   [](const Best& a, const Best& b) { return a.p > b.p; });
  // Winner: the larger probability; a tie between polarities goes to "not
  // competent". With statements of one polarity only, that one (also when
  // every probability is 0: there is no "not competent" statement to win).
  const bool any_incompetent = std::any_of(statements_.begin(), statements_.end(),
                                           [](const ExpertStatement& s) { return !s.competent; });
  r.competent = !any_incompetent || r.p_competent > r.p_incompetent;
  auto polarity = [&](const Best& b) { return statements_[b.statement].competent; };
  auto winner = std::find_if(best.begin(), best.end(),
                             [&](const Best& b) { return polarity(b) == r.competent; });
  r.explanation = Evidence(winner->statement, winner->environment, v, membership);
  r.applies = r.explanation.p >= method_.expert_threshold;
  best.erase(winner);
  // The other polarity's best first, so a conflict is always visible.
  auto other = std::find_if(best.begin(), best.end(),
                            [&](const Best& b) { return polarity(b) != r.competent; });
  if (other != best.end()) std::rotate(best.begin(), other, other + 1);
  for (size_t i = 0; i < best.size() && i < alternatives; ++i) {
    r.alternatives.push_back(Evidence(best[i].statement, best[i].environment, v, membership));
  }
  return r;
}

std::vector<ExpertEvidence> ExpertModel::Preview(const ExpertStatement& statement) const {
  std::vector<double> s = RelatednessFor(statement);
  std::vector<ExpertEvidence> out;
  for (size_t e = 0; e < env_names_.size(); ++e) {
    ExpertEvidence ev = MakeEvidence(statement, env_names_[e], 1.0, s[e]);
    if (auto it = statement.graph.find(e);
        it != statement.graph.end() && it->second.first >= s[e]) {
      ev.path = it->second.second;
    }
    out.push_back(std::move(ev));
  }
  std::stable_sort(out.begin(), out.end(), Better);
  return out;
}

}  // namespace kenning::reasoning
