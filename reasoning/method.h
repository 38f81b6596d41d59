#ifndef KENNING_REASONING_METHOD_H_
#define KENNING_REASONING_METHOD_H_

#include <cstdint>
#include <string>
#include <vector>

#include "base/status_or.h"

namespace kenning::reasoning {

//! How a frame's visual embedding is compared with memory and references.
enum class VisualFeatures {
  kRaw,           //!< the embedder's vector as it is (the paper)
  kL2Normalised,  //!< unit length first (deep-kNN out-of-distribution practice)
};

//! How CA-zero measures that a frame is known.
enum class KnownMeasure {
  //! exp(−min ‖G−h‖² / S²) over memory h (the paper, section 3.3).
  kNearestKernel,
  //! max of the nearest kernel and the environment overlap: the Bhattacharyya
  //! coefficient Σ_e sqrt(v_e(G) v_e(h)) of the frame's and the memory's
  //! visual-relatedness distributions over reference environments, so that an
  //! answer generalises to the environment it was given in.
  kEnvironmentOverlap,
};

//! How CA-expert relates a frame to a reference environment (v_e(G)).
enum class VisualRelatedness {
  //! Gaussian kernel exp(−‖G − mean_e‖²) to the class-mean prototype in the
  //! space normalised to mean pairwise distance 1 (the paper, section 4).
  kPrototypeKernel,
  //! The share of kernel mass Σ_{i∈e} k(G, r_i) / Σ_i k(G, r_i), k Gaussian
  //! with the calibrated S*: a posterior over environments.
  kKernelMassShare,
};

//! How CA-expert relates a concept to an environment's name (s_e(c)).
enum class SemanticRelatedness {
  //! Gaussian kernel exp(−‖c − e‖²) in the word space normalised to mean
  //! pairwise distance 1 (the paper).
  kEuclideanKernel,
  //! Cosine similarity clipped at 0 (insensitive to word frequency / norm).
  kCosine,
};

//! How CA-zero searches its memory. Exact search up to `approximate_above`
//! experiences (a filtered scan, the same answer as a full one); above it,
//! HNSW graphs (search/hnsw_index.h) over the experiences present when
//! the graphs were built, plus an exact scan of those added since. Once more
//! than `tail_limit` are outside the graphs, the competence service rebuilds
//! them on its background thread (Memory::NeedsIndex, Memory::Indexed).
struct MemoryIndexConfig {
  int64_t approximate_above = 100'000;
  int64_t tail_limit = 8192;
  int m = 24;                 //!< HNSW graph degree (bench/assess_bench BM_AssessDefault1M)
  int ef_construction = 200;  //!< HNSW build-time candidate list
  int ef_search = 64;         //!< HNSW query-time candidate list
  int build_threads = 0;      //!< 0: all cores
};

//! How the per-frame pass over the reference images computes distances.
//! With `components` > 0, every distance is first estimated in the top
//! principal components of the reference images (centred at their mean μ):
//! ‖x−μ‖² + ‖y−μ‖² − 2 P(x−μ)·P(y−μ), the cross term of the parts outside
//! them dropped. The `rescore` smallest estimates (at least the method's
//! overlap_k) are then replaced by exact distances, so the nearest images
//! (which carry nearly all of a sharp kernel's mass) are exact and the far
//! ones, whose kernels are small, approximate. Used when there are more than
//! 4 × `rescore` reference images of dimension above 2 × `components`;
//! `components` 0: every distance exact.
struct ReferenceScanConfig {
  int components = 64;
  int rescore = 64;
};

//! How CA-expert scores a statement whose concept the knowledge graph does
//! not define, from word similarity alone (reasoning/ca_expert.h). Enabled,
//! each environment e gets q_e = σ(z_slope · z_e + cosine_slope · s_e +
//! intercept), the probability that e falls under the concept: s_e is the
//! cosine of the concept and the environment's name, z_e the same standardised
//! over the environments (how much e stands out among them). The statement
//! then scores Σ_e membership_e · q_e, like a concept the graph defines with
//! weights q_e. The slopes are fitted by `kenning eval-statements` on
//! validation concepts and the reference images, never on the test images.
//! Disabled, or without fit_share_width (no membership to sum over): the
//! paper's max over e of v_e · s_e.
struct WordCalibration {
  bool enabled = false;
  double z_slope = 0;
  double cosine_slope = 0;
  double intercept = 0;
};

//! CA-zero's probabilities calibrated on routes (reasoning/known_calibration.h).
//! Enabled, a frame's verdict comes from two logistic models, one per label
//! L: P(the robot's competence here is L) from the nearest memories of each
//! label, the nearest reference image, the label's share among the frame's
//! nearest neighbours of references and memory together, how the memory's
//! answers spread over the reference environments and the environment
//! overlap. `weights` (KnownCalibrationTerms() of them) are fitted by
//! `kenning eval --fit-known` on the validation half. The verdict is
//! incompetent at P(not competent) ≥ `stop_probability` and competent at
//! P(competent) ≥ 1 − (1 − stop_probability) / continue_weight.
struct KnownCalibration {
  bool enabled = false;
  std::vector<double> weights;
  double stop_probability = 0.9;
  //! The environment terms count for going on too once both labels have
  //! been answered (KnownCalibrationTermsOf); the weights must be fitted so.
  bool competent_environments = false;
};

//! A complete assessment method. Every answer names it.
struct MethodConfig {
  std::string name;
  VisualFeatures features = VisualFeatures::kL2Normalised;
  KnownMeasure known = KnownMeasure::kNearestKernel;
  VisualRelatedness visual = VisualRelatedness::kKernelMassShare;
  SemanticRelatedness semantic = SemanticRelatedness::kCosine;
  //! CA-zero's environment overlap compares kernel-mass shares over the k
  //! nearest reference images only (0: all). Over all references the share
  //! is close to the class prior (the far images' mass dominates) and every
  //! frame would overlap every memory; the nearest ones give a sharp one.
  int overlap_k = 0;
  //! For concepts the knowledge graph defines (a set of environments), use a
  //! kernel-mass share whose width is fitted to the references (leave-one-out
  //! likelihood of each image's own environment) and sum it over the set.
  //! At S* the share is spread thin (a forest photo ~0.13 forest), which
  //! ranks well under the paper's max but never reaches a threshold as a sum.
  bool fit_share_width = false;
  //! The environment overlap's shares at the fitted width too (with
  //! fit_share_width), not at S*.
  bool sharp_overlap = false;
  double known_threshold = 0.5;  //!< P(known) at or above: the environment is known
  //! What an unsafe `continue` (told to go on where the robot is not
  //! competent) costs, in units of one unneeded question to a human (≥ 1).
  //! With P(known) read as the chance that the memory's label is right,
  //! continuing costs continue_weight × (1 − P) and asking costs the
  //! (1 − known_threshold) that makes weight 1 the plain threshold, so a
  //! competent verdict needs P(known) ≥ ContinueThreshold(); an incompetent
  //! one (request_assistance, the safe side) keeps known_threshold.
  double continue_weight = 1;
  //! The environment overlap only for frames the references cover: a frame
  //! whose kernel to its nearest reference image, exp(−d²/S*²), is below
  //! `overlap_min_coverage`, or whose largest environment share is below
  //! `overlap_min_peak` (a diffuse distribution), gets no neighbourhood, so
  //! CA-zero falls back to the nearest-memory kernel for it. 0: off.
  double overlap_min_coverage = 0;
  double overlap_min_peak = 0;
  //! Whether the environment overlap may decide `continue`. False: the
  //! overlap compares the frame with the memories that are not competent
  //! only (it can decide request_assistance); an overlap with a competent
  //! memory is not evidence enough to go on, since two environments the
  //! references do not show spread over the same reference environments.
  //! Going on then needs visual nearness (the nearest-memory kernel).
  bool overlap_continues = true;
  //! Propagated frames that add nothing: a frame an answer labels is not
  //! stored when it lies nearer than merge_fraction × the kernel width to
  //! the answered frame or to one of the last 32 frames kept from the same
  //! answer, of the same label (its kernel to that one is then ≥
  //! exp(−merge_fraction²): 0.99 at 0.1). A robot that waits 60 s at 10
  //! frames/s for an answer adds one row, not 600. 0: every frame is stored
  //! (the paper).
  double merge_fraction = 0;
  //! Hysteresis on the safe side: within a session, a frame right after one
  //! told request_assistance that nobody would know (ask_human) keeps the
  //! stop while the evidence that the robot is not competent there is at
  //! least stop_hold × the threshold that stopped it: CA-zero's P(known) of
  //! a not-competent memory against known_threshold, or a not-competent
  //! statement's P against expert_threshold. A continue never holds (it
  //! always needs its full evidence). 0: off (the paper).
  double stop_hold = 0;
  int competence_k = 1;                //!< 1: nearest label (paper); >1: kernel-weighted k nearest
  double expert_threshold = 0.5;       //!< P(statement) at or above: the statement applies
  WordCalibration word_calibration;    //!< statements the knowledge graph does not define
  KnownCalibration known_calibration;  //!< CA-zero calibrated on routes
  MemoryIndexConfig memory_index;      //!< how the memory is searched (not the answer's meaning)
  ReferenceScanConfig reference_scan;  //!< how the reference images are scanned (likewise)
};

//! The paper's method, taken literally (reproducible baseline).
MethodConfig PaperMethod();
//! kenning's default: the improvements `kenning eval` supports.
MethodConfig DefaultMethod();

//! P(known) a competent verdict (action continue) needs:
//! 1 − (1 − StopThreshold(method)) / continue_weight; StopThreshold at weight 1.
double ContinueThreshold(const MethodConfig& method);
//! P(known) an incompetent verdict (request_assistance) needs: the
//! calibration's stop_probability when it is enabled, else known_threshold.
double StopThreshold(const MethodConfig& method);

//! "paper" or "default"; NotFound names the methods that exist.
StatusOr<MethodConfig> MethodByName(const std::string& name);
std::vector<std::string> MethodNames();

//! A method by name with settings changed, for comparing variants:
//! "NAME/key=value/…" with keys threshold (known_threshold), weight
//! (continue_weight), coverage (overlap_min_coverage), peak
//! (overlap_min_peak), k (overlap_k), overlap_continues (0 or 1), merge
//! (merge_fraction), hold (stop_hold), calibrated (known_calibration.enabled,
//! 0 or 1), stop (known_calibration.stop_probability), envs
//! (known_calibration.competent_environments, 0 or 1). The variant is named by the whole
//! spec. NotFound for an unknown method, InvalidArgument for an unknown key
//! or a value that is not a number.
StatusOr<MethodConfig> MethodFromSpec(const std::string& spec);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_METHOD_H_
