#ifndef KENNING_REASONING_VISUAL_SPACE_H_
#define KENNING_REASONING_VISUAL_SPACE_H_

#include <memory>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "reasoning/method.h"
#include "search/batched_scan.h"
#include "search/half.h"
#include "search/types.h"

namespace kenning::reasoning {

//! An orthonormal basis P (r × d) of a subspace and a centre μ, for exact
//! lower bounds on distances: Project stores P(x − μ) in `projected` (r
//! floats) and returns ‖(I − PᵀP)(x − μ)‖, the rest. For any x, y,
//! ‖P(x−μ) − P(y−μ)‖² + (rest_x − rest_y)² ≤ ‖x − y‖² (Pythagoras and the
//! triangle inequality), so a search may skip rows whose bound is too large.
struct BoundProjection {
  search::Vector mean;   //!< d
  search::Matrix basis;  //!< r × d, orthonormal rows
  int dim() const { return static_cast<int>(basis.rows()); }
  float Project(const float* x, float* projected) const;
  //! Spans the environment prototypes (E × d) around the mean image `mean`,
  //! and `directions` (k × d, any k ≥ 0).
  static BoundProjection Spanning(const search::Matrix& prototypes, const search::Vector& mean,
                                  const search::Matrix& directions);
};

//! One reference environment as the reasoning layer sees it.
struct EnvironmentImages {
  std::string name;
  search::Matrix embeddings;  //!< n_e × d raw embedder output, one image per row
  std::string phrase;         //!< words for the semantic space ("living room"); empty: the name
};

//! The reference environments in a method's visual feature space, scaled so
//! that the mean pairwise distance between reference images is 1. Immutable
//! after Build; safe to share between threads.
class VisualSpace {
 public:
  //! `kernel_width` is S* in the normalised space (see Calibrate in
  //! search/calibration.h); `mean_pairwise_distance` the scale of the
  //! method's features (both computed by the caller on the same features).
  //! InvalidArgument for an empty set, an empty environment or mixed dimensions.
  static StatusOr<VisualSpace> Build(const std::vector<EnvironmentImages>& environments,
                                     const MethodConfig& method, double mean_pairwise_distance,
                                     double kernel_width);

  //! The method's features of a raw embedding, in normalised units.
  search::Vector Features(const search::Vector& raw) const;
  //! The same for every row of `raw` (n × d).
  search::Matrix Features(const search::Matrix& raw) const;

  //! v_e(G) for every environment e (size environment_count()), from features
  //! `g` (see Features). Kernel-mass shares sum to 1; prototype kernels lie in (0, 1].
  std::vector<double> Relatedness(const search::Vector& g) const;

  //! The kernel-mass share of each environment among the method's overlap_k
  //! nearest reference images (all when 0): the distribution CA-zero's
  //! environment overlap compares. Sums to 1, or all zero for a frame the
  //! references do not cover (MethodConfig::overlap_min_coverage, overlap_min_peak).
  std::vector<double> Neighbourhood(const search::Vector& g) const;

  //! Both distributions from one pass over the reference images (the
  //! per-frame hot path): `relatedness` only when `with_relatedness`,
  //! `neighbourhood` only when the method uses the environment overlap.
  struct Distributions {
    std::vector<double> relatedness, neighbourhood;
    //! The kernel-mass share at share_width() (only when the method fits it):
    //! the frame's distribution over environments, for concepts the
    //! knowledge graph defines as sets of environments.
    std::vector<double> membership;
    //! With the neighbourhood: the squared distances to the overlap_k
    //! nearest reference images (all when there are no more), ascending
    //! (KnownCalibration reads them).
    std::vector<float> reference_d2;
  };
  Distributions Distribute(const search::Vector& g, bool with_relatedness) const;

  //! Neighbourhood of every row of `g` (n × d features), from blocked matrix
  //! products: for bulk memory builds. Equal to Neighbourhood row by row up to
  //! float rounding.
  std::vector<std::vector<double>> Neighbourhoods(const search::Matrix& g) const;

  //! The span of the environment prototypes, for Memory's distance bounds.
  const std::shared_ptr<const BoundProjection>& projection() const { return projection_; }

  const MethodConfig& method() const { return method_; }

  //! Passes over the reference images so far and the frames they served
  //! (concurrent frames share passes; see BatchedScan).
  search::BatchedScan::Counts scan_counts() const { return scan_->counts(); }

  size_t environment_count() const { return names_.size(); }
  const std::string& name(size_t e) const { return names_[e]; }
  const std::vector<std::string>& names() const { return names_; }
  int dim() const { return static_cast<int>(prototypes_.cols()); }
  double kernel_width() const { return kernel_width_; }
  //! The width of the membership share (= kernel_width() unless the method
  //! fits it, see MethodConfig::fit_share_width).
  double share_width() const { return share_width_; }
  //! The width of the environment overlap's shares (share_width() with
  //! MethodConfig::sharp_overlap, else kernel_width()).
  double overlap_width() const { return method_.sharp_overlap ? share_width_ : kernel_width_; }
  double scale() const { return scale_; }
  //! The principal components the per-frame scan estimates distances in
  //! (ReferenceScanConfig); 0 when every distance is exact.
  int sketch_components() const { return sketch_ ? static_cast<int>(sketch_->basis.rows()) : 0; }
  const search::Matrix& images() const { return images_; }               //!< N × d normalised
  const std::vector<int>& image_environment() const { return env_of_; }  //!< N

 private:
  // A frame's squared distances to every reference image (d2, N), and the
  // images whose distances are exact when the others are the sketch's
  // estimates: `exact` (ascending, exact_count of them), every other d2 at
  // least `floor`. No sketch: exact_count 0, every distance exact.
  struct Scan {
    const float* d2 = nullptr;
    const Eigen::Index* exact = nullptr;
    Eigen::Index exact_count = 0;
    float floor = 0;
  };
  // Into per-thread buffers (valid until the thread's next call).
  Scan SquaredDistances(const search::Vector& g) const;
  // Stores rows [first, first + rows) of images_ as halves and puts the
  // halves' values back into images_, so that every use of the reference
  // images (the per-frame scan of the halves, bulk products, prototypes)
  // sees the same numbers.
  void RoundToHalf(Eigen::Index first, Eigen::Index rows);
  std::vector<double> PrototypeKernels(const search::Vector& g) const;
  // With `neighbourhood`, all zero for a frame the references do not cover
  // (Covered).
  // `nearest_d2`, when given: the k nearest squared distances (all when k is 0
  // or at least the image count), ascending.
  std::vector<double> KernelShare(const Scan& scan, Eigen::Index k, double width,
                                  bool neighbourhood = false,
                                  std::vector<float>* nearest_d2 = nullptr) const;
  // Whether a frame with this neighbourhood share and squared distance to its
  // nearest reference image is covered (MethodConfig::overlap_min_coverage,
  // overlap_min_peak).
  bool Covered(const std::vector<double>& share, float nearest_d2) const;

  // The reference images in their top principal components (see
  // ReferenceScanConfig): basis P (r × d, orthonormal rows), the mean μ,
  // P(y − μ) for every image as the columns of `projected` (r × N: a frame's
  // N estimates are one weighted sum of its r rows) and ‖y − μ‖² (N).
  struct Sketch {
    search::Vector mean;
    search::Matrix basis, projected;
    search::Vector centred_norms;
    Eigen::Index rescore = 0;
    // dots[i] = P(x − μ)·P(y_i − μ) in, the estimated ‖x − y_i‖² out, for a
    // frame with ‖x − μ‖² = centred_norm.
    void Estimate(float centred_norm, float* dots) const;
  };
  // ‖g − y_i‖² from g·y_i and ‖g‖² = gg (clamped at 0).
  float FromDot(Eigen::Index i, float dot, float gg) const;
  static std::shared_ptr<const Sketch> BuildSketch(const search::Matrix& images,
                                                   const ReferenceScanConfig& config,
                                                   int overlap_k);
  // Replaces the sketch's estimates in d2 (N) by exact distances for the
  // `rescore` smallest; exact(indices, count, out) computes those. The
  // indices go into a per-thread buffer the answer points to.
  template <typename Exact>
  Scan Rescore(float* d2, const Exact& exact) const;

  MethodConfig method_;
  double share_width_ = 0;
  std::vector<std::string> names_;
  search::Matrix images_;                  // N × d, features / scale_, rounded to half precision
  std::vector<search::Half> images_half_;  // the same, N × d row-major, for the per-frame scan
  search::Vector image_norms_;             // N, squared norms of images_ rows
  std::vector<int> env_of_;
  search::Matrix prototypes_;  // E × d, class means of images_ rows
  std::shared_ptr<const BoundProjection> projection_;
  std::shared_ptr<const Sketch> sketch_;  // null: exact distances
  // Concurrent frames' scans of images_ share passes (copies share it too;
  // it only groups scans of the same matrix).
  std::shared_ptr<search::BatchedScan> scan_ = std::make_shared<search::BatchedScan>();
  double scale_ = 1;
  double kernel_width_ = 1;
};

//! Scale (mean pairwise distance of the method's features of every reference
//! image) and S* (paper 3.2) of those features divided by the scale.
struct SpaceCalibration {
  double scale = 1;
  double kernel_width = 1;  //!< S* in normalised units
  int64_t images = 0;
};
StatusOr<SpaceCalibration> CalibrateSpace(const std::vector<EnvironmentImages>& environments,
                                          const MethodConfig& method);

//! Applies the method's feature transform (L2 normalisation or none) to `raw`.
search::Vector TransformFeatures(const search::Vector& raw, VisualFeatures features);

//! The kernel width for kernel-mass shares that best predicts each reference
//! image's own environment from the others (leave-one-out likelihood over a
//! log grid from kernel_width/20 to 2·kernel_width). `images` are N × d
//! normalised features, `env_of` their environments.
double FitShareWidth(const search::Matrix& images, const std::vector<int>& env_of,
                     double kernel_width);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_VISUAL_SPACE_H_
