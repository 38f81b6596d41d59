#ifndef KENNING_REASONING_CA_EXPERT_H_
#define KENNING_REASONING_CA_EXPERT_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "reasoning/method.h"
#include "search/types.h"

namespace kenning::reasoning {

//! A competence statement as CA-expert uses it.
struct ExpertStatement {
  int64_t id = 0;
  bool competent = false;  //!< polarity: "competent in X" (true) / "not competent in X"
  std::string text;
  std::string concept_name;
  search::Vector concept_vector;  //!< the concept's phrase in the word space
  //! What the knowledge graph states about an environment (by index) and the
  //! concept: semantic relatedness 1 (times the edge weights) along an is_a
  //! path, 0 for environments it leaves out once it places any; it replaces
  //! the word similarity, with the path that explains it.
  std::map<size_t, std::pair<double, std::string>> graph;
};

//! One environment's part of a statement scored as a sum (see ExpertEvidence).
struct ExpertTerm {
  std::string environment;
  double visual = 0;    //!< the frame's membership share of the environment
  double semantic = 0;  //!< the environment's weight under the concept
};

//! One statement's candidate explanation. Always p = visual × semantic:
//! - rule "max" (the paper; concepts without a set): the environment e that
//!   maximises v_e(G) · s_e(c), visual = v_e(G), semantic = s_e(c);
//! - rule "sum" (a concept the graph defines as a set of environments, or
//!   word similarity calibrated into weights): p = Σ_e m_e · w_e over the
//!   `terms`; visual = Σ m_e over the environments with w_e > 0 (the frame's
//!   probability of being in one of them), semantic = p / visual (their
//!   weight, averaged as the frame is in them: 1 for plain is_a edges);
//!   environment and path are those of the largest term.
struct ExpertEvidence {
  int64_t statement_id = 0;
  std::string statement;
  bool competent = false;
  std::string environment;
  double visual = 0;
  double semantic = 0;
  double p = 0;                   //!< visual × semantic, the statement's probability
  std::string path;               //!< knowledge-graph path when the graph supplied the weight
  std::string rule = "max";       //!< "max" or "sum"
  std::vector<ExpertTerm> terms;  //!< rule "sum": the terms above 0.001, largest first
};

//! Word-similarity calibration (MethodConfig::word_calibration): the
//! standardised similarities z_e = (s_e − mean) / sd over the environments
//! (0 when they are all equal), and q_e for one environment.
std::vector<double> StandardisedSimilarity(const std::vector<double>& s);
//! Whether `method` calibrates word similarity: enabled, and a membership
//! share to sum the weights over (MethodConfig::fit_share_width).
bool Calibrates(const MethodConfig& method);
double CalibratedWordWeight(const WordCalibration& c, double z, double s);

//! CA-expert's answer for one frame.
struct ExpertResult {
  bool has_statements = false;
  double p_incompetent = 0;    //!< max over "not competent" statements
  double p_competent = 0;      //!< max over "competent" statements
  bool applies = false;        //!< the winning probability reaches the method's threshold
  bool competent = false;      //!< the winning polarity (meaningful when applies)
  ExpertEvidence explanation;  //!< the argmax of the winning polarity
  std::vector<ExpertEvidence> alternatives;  //!< next best, the other polarity's best first
};

//! The reference environments' names in the word space, and the statements
//! with their semantic relatedness to every environment, computed once when
//! statements or references change (never per frame). Immutable; thread-safe.
class ExpertModel {
 public:
  ExpertModel() = default;
  //! `environment_vectors` is E × D (one phrase embedding per reference
  //! environment, in VisualSpace order). InvalidArgument on dimension mismatch.
  static StatusOr<ExpertModel> Build(const search::Matrix& environment_vectors,
                                     const std::vector<std::string>& environment_names,
                                     std::vector<ExpertStatement> statements,
                                     const MethodConfig& method);

  //! s_e(c) of a concept vector for every environment (the method's rule).
  std::vector<double> SemanticRelatedness(const search::Vector& concept_vector) const;

  //! Combines the frame's visual relatedness `v` (size E) with every statement.
  //! Conflicts: the larger probability wins, ties go to "not competent" (the
  //! safe side); the losing side's best stays in `alternatives`.
  //! `membership` (may be empty): the frame's distribution over environments
  //! for statements whose concept the graph defines; they score the sum of
  //! membership over the concept's environments (a probability), the others
  //! the paper's max of v × semantic. Statements calibrated from word
  //! similarity (MethodConfig::word_calibration) are sums too.
  ExpertResult Assess(const std::vector<double>& v, size_t alternatives = 3,
                      const std::vector<double>& membership = {}) const;

  //! For a statement not saved: every environment's evidence, best first, for
  //! a frame that looks exactly like the environment (v_e = 1).
  std::vector<ExpertEvidence> Preview(const ExpertStatement& statement) const;

  size_t statement_count() const { return statements_.size(); }
  const MethodConfig& method() const { return method_; }
  const std::vector<std::string>& environment_names() const { return env_names_; }
  double semantic_scale() const { return scale_; }

 private:
  std::vector<double> RelatednessFor(const ExpertStatement& s) const;
  // The statement's evidence at `environment` (rule "max") or over the
  // membership (rule "sum", when membership is given and the statement sums).
  ExpertEvidence Evidence(size_t statement, size_t environment, const std::vector<double>& v,
                          const std::vector<double>& membership) const;
  bool Sums(size_t statement, const std::vector<double>& membership) const;

  MethodConfig method_;
  search::Matrix env_vectors_;  // E × D
  std::vector<std::string> env_names_;
  double scale_ = 1;  // mean pairwise distance of env_vectors_ rows
  std::vector<ExpertStatement> statements_;
  std::vector<std::vector<double>> semantic_;  // statement × E
  std::vector<bool> sets_;                     // statement scores as a set (graph or calibrated)
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_CA_EXPERT_H_
