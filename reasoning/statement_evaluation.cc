#include "reasoning/statement_evaluation.h"

#include <array>
#include <cmath>
#include <unordered_map>

#include <Eigen/Cholesky>

#include "reasoning/ca_expert.h"
#include "reasoning/statement_compiler.h"

namespace kenning::reasoning {
namespace {

ontology::CompetenceStatement NotCompetentIn(const std::string& concept_text) {
  ontology::CompetenceStatement s;
  s.polarity = ontology::Polarity::kNotCompetent;
  s.concept_text = concept_text;
  return s;
}

}  // namespace

StatusOr<ReferenceFrames> QueryFrames(const VisualSpace& visual, const LabelledSet& queries) {
  std::unordered_map<std::string, int> index;
  for (size_t e = 0; e < visual.environment_count(); ++e)
    index[visual.name(e)] = static_cast<int>(e);
  ReferenceFrames out;
  out.images_per_environment.assign(visual.environment_count(), 0);
  for (Eigen::Index i = 0; i < queries.x.rows(); ++i) {
    const std::string& name = queries.classes[static_cast<size_t>(queries.label[i])];
    auto it = index.find(name);
    if (it == index.end()) {
      return InvalidArgumentError("query class '" + name + "' is no reference environment");
    }
    VisualSpace::Distributions d =
        visual.Distribute(visual.Features(search::Vector(queries.x.row(i).transpose())), true);
    out.environment.push_back(it->second);
    ++out.images_per_environment[static_cast<size_t>(it->second)];
    out.relatedness.push_back(std::move(d.relatedness));
    if (!d.membership.empty()) out.membership.push_back(std::move(d.membership));
  }
  return out;
}

StatusOr<std::vector<bool>> EnvironmentsUnder(const std::string& concept_text,
                                              const ontology::KnowledgeGraph& truth,
                                              const StatementWorld& world) {
  KENNING_ASSIGN_OR_RETURN(ExpertStatement st,
                           CompileStatement(truth, NotCompetentIn(concept_text), world.environments,
                                            *world.semantic, world.method));
  std::vector<bool> under(world.environments.size(), false);
  bool any = false;
  for (const auto& [e, weight] : st.graph) {
    under[e] = weight.first > 0;
    any = any || under[e];
  }
  if (!any) {
    return InvalidArgumentError("the knowledge graph places no reference environment under '" +
                                concept_text + "'");
  }
  return under;
}

StatusOr<StatementRates> RateStatement(const std::string& concept_text,
                                       const ontology::KnowledgeGraph& graph,
                                       const ontology::KnowledgeGraph& truth,
                                       const StatementWorld& world, const ReferenceFrames& frames) {
  KENNING_ASSIGN_OR_RETURN(std::vector<bool> under, EnvironmentsUnder(concept_text, truth, world));
  KENNING_ASSIGN_OR_RETURN(ExpertStatement st,
                           CompileStatement(graph, NotCompetentIn(concept_text), world.environments,
                                            *world.semantic, world.method));
  KENNING_ASSIGN_OR_RETURN(
      ExpertModel model,
      ExpertModel::Build(world.environment_words, world.environments, {st}, world.method));
  StatementRates r;
  r.concept_text = concept_text;
  for (size_t e = 0; e < under.size(); ++e) {
    if (under[e]) r.under.push_back(world.environments[e]);
  }
  static const std::vector<double> kNone;
  for (size_t i = 0; i < frames.environment.size(); ++i) {
    const ExpertResult a = model.Assess(frames.relatedness[i], 0,
                                        frames.membership.empty() ? kNone : frames.membership[i]);
    const bool acted = a.applies && !a.competent;
    if (under[static_cast<size_t>(frames.environment[i])]) {
      ++r.under_frames;
      r.under_acted += acted;
    } else {
      ++r.other_frames;
      r.other_acted += acted;
    }
  }
  return r;
}

StatusOr<WordCalibration> FitWordCalibration(const std::vector<std::string>& concepts,
                                             const ontology::KnowledgeGraph& truth,
                                             const StatementWorld& world) {
  // Rows (z, s, 1) with their labels.
  std::vector<std::array<double, 3>> x;
  std::vector<double> y;
  MethodConfig plain = world.method;
  plain.word_calibration.enabled = false;
  KENNING_ASSIGN_OR_RETURN(ExpertModel words, ExpertModel::Build(world.environment_words,
                                                                 world.environments, {}, plain));
  for (const std::string& c : concepts) {
    KENNING_ASSIGN_OR_RETURN(std::vector<bool> under, EnvironmentsUnder(c, truth, world));
    KENNING_ASSIGN_OR_RETURN(PhraseVectors p, world.semantic->Embed(c));
    const std::vector<double> s = words.SemanticRelatedness(SemanticSpace::For(p, plain));
    const std::vector<double> z = StandardisedSimilarity(s);
    for (size_t e = 0; e < s.size(); ++e) {
      x.push_back({z[e], s[e], 1.0});
      y.push_back(under[e] ? 1.0 : 0.0);
    }
  }
  if (x.empty()) return InvalidArgumentError("no validation concepts to fit the word calibration");
  // Newton's method on the ridge-penalised log-likelihood (the intercept
  // unpenalised); a few steps converge on a few hundred rows.
  constexpr double kRidge = 1e-2;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (int step = 0; step < 50; ++step) {
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < x.size(); ++i) {
      const Eigen::Vector3d xi(x[i][0], x[i][1], x[i][2]);
      const double q = 1.0 / (1.0 + std::exp(-w.dot(xi)));
      gradient += (y[i] - q) * xi;
      hessian -= q * (1 - q) * xi * xi.transpose();
    }
    for (int k = 0; k < 2; ++k) {
      gradient[k] -= kRidge * w[k];
      hessian(k, k) -= kRidge;
    }
    const Eigen::Vector3d delta = hessian.ldlt().solve(-gradient);
    w += delta;
    if (delta.norm() < 1e-10) break;
  }
  WordCalibration c;
  c.enabled = true;
  c.z_slope = w[0];
  c.cosine_slope = w[1];
  c.intercept = w[2];
  return c;
}

}  // namespace kenning::reasoning
