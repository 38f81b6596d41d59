#include "reasoning/visual_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "search/calibration.h"
#include "search/dot_product.h"
#include "search/knn.h"
#include "search/negative_exp.h"
#include "search/normalization.h"
#include "search/smallest.h"
#include "search/weighted_rows.h"

namespace kenning::reasoning {

namespace {

// Principal directions the memory's lower bounds keep besides the
// prototypes' span: with 128, the 16 nearest memories of a scene15 photo
// among 1,257 others leave about 15% of the rows to score exactly, against
// about 70% with the span alone (MobileNetV2, L2-normalised).
constexpr Eigen::Index kBoundDirections = 128;

// The top r principal directions of `centred` (n × d, rows centred), r × d
// orthonormal rows, by `rounds` of subspace iteration on CᵀC from a seeded
// Gaussian start with 16 spare directions, then Rayleigh-Ritz: the
// eigenvectors of the n × (r + 16) projection's Gram matrix.
Eigen::MatrixXf PrincipalDirections(const Eigen::MatrixXf& centred, Eigen::Index r, int rounds) {
  const Eigen::Index n = centred.rows(), d = centred.cols();
  const Eigen::Index width = std::min(r + 16, std::min(n, d));
  std::mt19937 rng(20240601);
  std::normal_distribution<float> normal;
  Eigen::MatrixXf q(d, width);
  for (Eigen::Index j = 0; j < width; ++j) {
    for (Eigen::Index i = 0; i < d; ++i) q(i, j) = normal(rng);
  }
  for (int round = 0; round < rounds; ++round) {
    const Eigen::MatrixXf y = centred.transpose() * (centred * q);
    Eigen::HouseholderQR<Eigen::MatrixXf> qr(y);
    q = qr.householderQ() * Eigen::MatrixXf::Identity(d, width);
  }
  const Eigen::MatrixXf b = centred * q;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXf> eigen(b.transpose() * b);
  // Eigenvalues ascend: the last r columns, largest first.
  const Eigen::MatrixXf top = eigen.eigenvectors().rightCols(r).rowwise().reverse();
  return (q * top).transpose();
}

// The memory's lower bounds (BoundProjection): the prototypes' span, and
// the images' main directions too when they take at least half of the
// images' variance that the span leaves out. Each direction costs a float a
// memory row and a term a bound; only then does it rule out enough rows to
// pay (MobileNetV2's scene15 features: 0.569 of the variance outside the
// span, 0.167 outside span and directions, the HTTP benchmark's distinct
// frames +18%; clustered random vectors: 0.105 and 0.082, and the bound
// ruled out no more while costing 1.5× an assessment).
BoundProjection BoundFor(const search::Matrix& images, const search::Matrix& prototypes) {
  const search::Vector mean = images.colwise().mean().transpose();
  const Eigen::Index n = images.rows(), d = images.cols();
  BoundProjection span = BoundProjection::Spanning(prototypes, mean, search::Matrix(0, d));
  const Eigen::Index r = std::min<Eigen::Index>(kBoundDirections, std::min(n, d) / 2);
  if (r <= span.dim()) return span;
  const Eigen::MatrixXf centred = images.rowwise() - mean.transpose();
  BoundProjection wide =
      BoundProjection::Spanning(prototypes, mean, PrincipalDirections(centred, r, 2));
  const double total = centred.cast<double>().squaredNorm();
  auto left_out = [&](const BoundProjection& p) {
    return total - (centred * p.basis.transpose()).cast<double>().squaredNorm();
  };
  return left_out(wide) <= 0.5 * left_out(span) ? wide : span;
}

}  // namespace

search::Vector TransformFeatures(const search::Vector& raw, VisualFeatures features) {
  if (features == VisualFeatures::kRaw) return raw;
  float norm = raw.norm();
  return norm > 0 ? search::Vector(raw / norm) : raw;
}

StatusOr<SpaceCalibration> CalibrateSpace(const std::vector<EnvironmentImages>& environments,
                                          const MethodConfig& method) {
  Eigen::Index total = 0;
  for (const auto& env : environments) total += env.embeddings.rows();
  if (environments.empty() || total == 0) {
    return InvalidArgumentError(
        "the reference set has no images; build one with "
        "'kenning references build'");
  }
  const Eigen::Index dim = environments.front().embeddings.cols();
  search::Matrix f(total, dim);
  Eigen::Index row = 0;
  for (const auto& env : environments) {
    if (env.embeddings.cols() != dim) {
      return InvalidArgumentError("reference environment '" + env.name + "' has dimension " +
                                  std::to_string(env.embeddings.cols()) + ", expected " +
                                  std::to_string(dim));
    }
    for (Eigen::Index i = 0; i < env.embeddings.rows(); ++i) {
      f.row(row++) =
          TransformFeatures(search::Vector(env.embeddings.row(i).transpose()), method.features)
              .transpose();
    }
  }
  KENNING_ASSIGN_OR_RETURN(search::MeanDistanceEstimate scale,
                           search::NormalizeToUnitMeanDistance(f));
  KENNING_ASSIGN_OR_RETURN(std::vector<double> d, search::NearestOtherDistances(f));
  KENNING_ASSIGN_OR_RETURN(search::KernelWidthSolution s, search::SolveKernelWidth(d));
  return SpaceCalibration{scale.mean, s.s, total};
}

double FitShareWidth(const search::Matrix& images, const std::vector<int>& env_of,
                     double kernel_width) {
  // Temperature scaling: the width w maximising the mean leave-one-out log
  // share of each image's own environment, over a log grid from S*/20 to
  // 2 S* (ratio 1.1 between steps). At most 600 images serve as queries
  // (every k-th, so each environment keeps its proportion).
  const Eigen::Index n = images.rows();
  const Eigen::Index step = std::max<Eigen::Index>(1, n / 600);
  std::vector<Eigen::Index> queries;
  for (Eigen::Index i = 0; i < n; i += step) queries.push_back(i);
  search::Matrix q(static_cast<Eigen::Index>(queries.size()), images.cols());
  for (size_t j = 0; j < queries.size(); ++j)
    q.row(static_cast<Eigen::Index>(j)) = images.row(queries[j]);
  const search::Vector norms = images.rowwise().squaredNorm();
  search::Matrix d2 = (q * images.transpose() * -2.0f).eval();
  for (Eigen::Index r = 0; r < d2.rows(); ++r) {
    d2.row(r) += norms.transpose();
    d2.row(r).array() += norms[queries[static_cast<size_t>(r)]];
  }
  double best_width = kernel_width, best_nll = std::numeric_limits<double>::infinity();
  for (double w = kernel_width / 20; w <= 2 * kernel_width; w *= 1.1) {
    const double s2 = w * w;
    double nll = 0;
    int used = 0;
    for (Eigen::Index r = 0; r < d2.rows(); ++r) {
      const Eigen::Index self = queries[static_cast<size_t>(r)];
      double min_d2 = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < n; ++i) {
        if (i != self) min_d2 = std::min<double>(min_d2, d2(r, i));
      }
      double own = 0, total = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        if (i == self) continue;
        const double k = std::exp(-(d2(r, i) - min_d2) / s2);
        total += k;
        if (env_of[static_cast<size_t>(i)] == env_of[static_cast<size_t>(self)]) own += k;
      }
      if (own <= 0) {
        if (total > 0) nll += 745;  // exp underflow: log(share) below −745
        ++used;
        continue;
      }
      nll -= std::log(own / total);
      ++used;
    }
    if (used > 0 && nll / used < best_nll) {
      best_nll = nll / used;
      best_width = w;
    }
  }
  return best_width;
}

StatusOr<VisualSpace> VisualSpace::Build(const std::vector<EnvironmentImages>& environments,
                                         const MethodConfig& method, double mean_pairwise_distance,
                                         double kernel_width) {
  if (environments.empty()) return InvalidArgumentError("the reference set has no environments");
  if (!(mean_pairwise_distance > 0) || !(kernel_width > 0)) {
    return InvalidArgumentError(
        "the visual scale and kernel width must be positive; calibrate "
        "the reference set first");
  }
  const Eigen::Index dim = environments.front().embeddings.cols();
  Eigen::Index total = 0;
  for (const auto& env : environments) {
    if (env.embeddings.rows() == 0) {
      return InvalidArgumentError("reference environment '" + env.name + "' has no images");
    }
    if (env.embeddings.cols() != dim) {
      return InvalidArgumentError("reference environment '" + env.name + "' has dimension " +
                                  std::to_string(env.embeddings.cols()) + ", expected " +
                                  std::to_string(dim));
    }
    total += env.embeddings.rows();
  }
  VisualSpace space;
  space.method_ = method;
  space.scale_ = mean_pairwise_distance;
  space.kernel_width_ = kernel_width;
  space.images_.resize(total, dim);
  space.images_half_.resize(static_cast<size_t>(total * dim));
  space.prototypes_.resize(static_cast<Eigen::Index>(environments.size()), dim);
  Eigen::Index row = 0;
  for (size_t e = 0; e < environments.size(); ++e) {
    const auto& env = environments[e];
    space.names_.push_back(env.name);
    space.images_.middleRows(row, env.embeddings.rows()) = space.Features(env.embeddings);
    space.RoundToHalf(row, env.embeddings.rows());
    space.prototypes_.row(static_cast<Eigen::Index>(e)) =
        space.images_.middleRows(row, env.embeddings.rows()).colwise().mean();
    space.env_of_.insert(space.env_of_.end(), env.embeddings.rows(), static_cast<int>(e));
    row += env.embeddings.rows();
  }
  space.image_norms_ = space.images_.rowwise().squaredNorm();
  space.share_width_ = kernel_width;
  if (method.fit_share_width && method.visual == VisualRelatedness::kKernelMassShare) {
    space.share_width_ = FitShareWidth(space.images_, space.env_of_, kernel_width);
  }
  space.projection_ =
      std::make_shared<const BoundProjection>(BoundFor(space.images_, space.prototypes_));
  if (method.visual == VisualRelatedness::kKernelMassShare ||
      method.known == KnownMeasure::kEnvironmentOverlap) {
    space.sketch_ = BuildSketch(space.images_, method.reference_scan, method.overlap_k);
  }
  return space;
}

std::shared_ptr<const VisualSpace::Sketch> VisualSpace::BuildSketch(
    const search::Matrix& images, const ReferenceScanConfig& config, int overlap_k) {
  const Eigen::Index n = images.rows(), d = images.cols(), r = config.components;
  const Eigen::Index rescore = std::max(config.rescore, overlap_k);
  if (r <= 0 || n <= 4 * rescore || d <= 2 * r) return nullptr;
  auto sketch = std::make_shared<Sketch>();
  sketch->rescore = rescore;
  sketch->mean = images.colwise().mean().transpose();
  const Eigen::MatrixXf centred = images.rowwise() - sketch->mean.transpose();
  sketch->basis = PrincipalDirections(centred, r, 4);
  sketch->projected = sketch->basis * centred.transpose();
  sketch->centred_norms = centred.rowwise().squaredNorm();
  return sketch;
}

void VisualSpace::Sketch::Estimate(float centred_norm, float* dots) const {
  for (Eigen::Index i = 0; i < centred_norms.size(); ++i) {
    dots[i] = std::max(0.0f, centred_norm + centred_norms[i] - 2.0f * dots[i]);
  }
}

float VisualSpace::FromDot(Eigen::Index i, float dot, float gg) const {
  return std::max(0.0f, image_norms_[i] - 2.0f * dot + gg);
}

template <typename Exact>
VisualSpace::Scan VisualSpace::Rescore(float* d2, const Exact& exact) const {
  thread_local std::vector<Eigen::Index> order;
  thread_local std::vector<float> values;
  const float floor = search::Smallest(d2, nullptr, images_.rows(), sketch_->rescore, &order);
  values.resize(order.size());
  exact(order.data(), static_cast<Eigen::Index>(order.size()), values.data());
  for (size_t j = 0; j < order.size(); ++j) d2[order[j]] = values[j];
  std::sort(order.begin(), order.end());
  return {d2, order.data(), static_cast<Eigen::Index>(order.size()), floor};
}

void VisualSpace::RoundToHalf(Eigen::Index first, Eigen::Index rows) {
  const Eigen::Index dim = images_.cols();
  float* features = images_.data() + first * dim;
  search::Half* half = images_half_.data() + first * dim;
  search::ToHalf(features, rows * dim, half);
  search::ToFloat(half, rows * dim, features);
}

BoundProjection BoundProjection::Spanning(const search::Matrix& prototypes,
                                          const search::Vector& mean,
                                          const search::Matrix& directions) {
  BoundProjection p;
  p.mean = mean;
  Eigen::MatrixXf centred(mean.size(), prototypes.rows() + directions.rows());  // d × (E + k)
  centred.leftCols(prototypes.rows()) = (prototypes.rowwise() - mean.transpose()).transpose();
  centred.rightCols(directions.rows()) = directions.transpose();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXf> qr(centred);
  const Eigen::Index rank = qr.rank();
  Eigen::MatrixXf q = qr.householderQ() * Eigen::MatrixXf::Identity(centred.rows(), rank);
  p.basis = q.transpose();
  return p;
}

float BoundProjection::Project(const float* x, float* projected) const {
  const Eigen::Index d = mean.size();
  thread_local search::Vector rest;
  rest = Eigen::Map<const search::Vector>(x, d) - mean;
  search::DotProducts(basis.data(), basis.rows(), static_cast<int>(d), rest.data(), projected);
  // The rest explicitly (not sqrt(‖x−μ‖² − ‖P(x−μ)‖²), which cancels):
  // x − μ − Bᵀ(P(x−μ)), the rows summed by the vector kernels.
  thread_local search::Vector along;
  along.resize(d);
  search::WeightedSumOfRows(basis.data(), basis.rows(), d, projected, along.data());
  rest -= along;
  return rest.norm();
}

search::Vector VisualSpace::Features(const search::Vector& raw) const {
  return TransformFeatures(raw, method_.features) / static_cast<float>(scale_);
}

search::Matrix VisualSpace::Features(const search::Matrix& raw) const {
  search::Matrix out(raw.rows(), raw.cols());
  for (Eigen::Index i = 0; i < raw.rows(); ++i) {
    out.row(i) = Features(search::Vector(raw.row(i).transpose())).transpose();
  }
  return out;
}

std::vector<double> VisualSpace::PrototypeKernels(const search::Vector& g) const {
  std::vector<double> v(names_.size(), 0.0);
  for (size_t e = 0; e < names_.size(); ++e) {
    double d2 = (prototypes_.row(static_cast<Eigen::Index>(e)).transpose() - g).squaredNorm();
    v[e] = std::exp(-d2);
  }
  return v;
}

VisualSpace::Scan VisualSpace::SquaredDistances(const search::Vector& g) const {
  thread_local std::vector<float> d2;
  const Eigen::Index n = images_.rows();
  const int dim = static_cast<int>(images_.cols());
  d2.resize(static_cast<size_t>(n));
  const float gg = g.squaredNorm();
  if (!sketch_) {
    scan_->DotProducts(images_half_.data(), n, dim, g.data(), d2.data());
    for (Eigen::Index i = 0; i < n; ++i)
      d2[static_cast<size_t>(i)] = FromDot(i, d2[static_cast<size_t>(i)], gg);
    return {d2.data()};
  }
  thread_local search::Vector centred, projected;
  centred = g - sketch_->mean;
  const float cc = centred.squaredNorm();
  const Eigen::Index r = sketch_->basis.rows();
  projected.resize(r);
  scan_->DotProducts(sketch_->basis.data(), r, dim, centred.data(), projected.data());
  search::WeightedSumOfRows(sketch_->projected.data(), r, n, projected.data(), d2.data());
  sketch_->Estimate(cc, d2.data());
  thread_local std::vector<const search::Half*> rows;
  return Rescore(d2.data(), [&](const Eigen::Index* index, Eigen::Index count, float* out) {
    rows.resize(static_cast<size_t>(count));
    for (Eigen::Index j = 0; j < count; ++j)
      rows[static_cast<size_t>(j)] = images_half_.data() + index[j] * dim;
    search::DotProductsOfRows(rows.data(), count, dim, g.data(), out);
    for (Eigen::Index j = 0; j < count; ++j) out[j] = FromDot(index[j], out[j], gg);
  });
}

std::vector<double> VisualSpace::Relatedness(const search::Vector& g) const {
  return Distribute(g, true).relatedness;
}

std::vector<double> VisualSpace::Neighbourhood(const search::Vector& g) const {
  return KernelShare(SquaredDistances(g), method_.overlap_k, overlap_width(), true);
}

VisualSpace::Distributions VisualSpace::Distribute(const search::Vector& g,
                                                   bool with_relatedness) const {
  Distributions out;
  const bool prototypes = method_.visual == VisualRelatedness::kPrototypeKernel;
  const bool overlap = method_.known == KnownMeasure::kEnvironmentOverlap;
  if (with_relatedness && prototypes) out.relatedness = PrototypeKernels(g);
  if (!overlap && (!with_relatedness || prototypes)) return out;
  const Scan d2 = SquaredDistances(g);
  if (with_relatedness && !prototypes) {
    out.relatedness = KernelShare(d2, 0, kernel_width_);
    if (method_.fit_share_width) out.membership = KernelShare(d2, 0, share_width_);
  }
  if (overlap) {
    out.neighbourhood =
        KernelShare(d2, method_.overlap_k, overlap_width(), true, &out.reference_d2);
  }
  return out;
}

std::vector<std::vector<double>> VisualSpace::Neighbourhoods(const search::Matrix& g) const {
  constexpr Eigen::Index kBlock = 1024;
  std::vector<std::vector<double>> out;
  out.reserve(static_cast<size_t>(g.rows()));
  for (Eigen::Index start = 0; start < g.rows(); start += kBlock) {
    const Eigen::Index rows = std::min(kBlock, g.rows() - start);
    const search::Matrix block = g.middleRows(start, rows);
    const search::Matrix d2 = search::PairwiseSquaredDistances(block, images_);
    if (!sketch_) {
      for (Eigen::Index r = 0; r < rows; ++r) {
        out.push_back(KernelShare({d2.row(r).data()}, method_.overlap_k, overlap_width(), true));
      }
      continue;
    }
    // The per-frame scan's estimates, with its exact rescores taken from d2.
    const search::Matrix centred = block.rowwise() - sketch_->mean.transpose();
    search::Matrix estimate = (centred * sketch_->basis.transpose()) * sketch_->projected;
    for (Eigen::Index r = 0; r < rows; ++r) {
      float* e = estimate.row(r).data();
      sketch_->Estimate(centred.row(r).squaredNorm(), e);
      const Scan scan =
          Rescore(e, [&](const Eigen::Index* index, Eigen::Index count, float* exact) {
            for (Eigen::Index j = 0; j < count; ++j) exact[j] = d2(r, index[j]);
          });
      out.push_back(KernelShare(scan, method_.overlap_k, overlap_width(), true));
    }
  }
  return out;
}

std::vector<double> VisualSpace::KernelShare(const Scan& scan, Eigen::Index k, double width,
                                             bool neighbourhood,
                                             std::vector<float>* nearest_d2) const {
  // A softmax of −d²/S² over the (k nearest) reference images, summed per
  // environment. Subtracting the smallest d² keeps far frames from underflowing.
  std::vector<double> v(names_.size(), 0.0);
  const float* d2 = scan.d2;
  const Eigen::Index n = images_.rows();
  const float inverse_s2 = static_cast<float>(1.0 / (width * width));
  thread_local std::vector<Eigen::Index> order;
  thread_local std::vector<float> t, w;
  const bool nearest = k > 0 && k < n;
  float min_d2 = 0;
  if (nearest) {
    // The k nearest among the exact distances are the k nearest of all when
    // the k-th of them lies below every other estimate.
    if (scan.exact_count < k ||
        !(search::Smallest(d2, scan.exact, scan.exact_count, k, &order) < scan.floor)) {
      search::Smallest(d2, nullptr, n, k, &order);
    }
    min_d2 = std::numeric_limits<float>::infinity();
    for (Eigen::Index i : order) min_d2 = std::min(min_d2, d2[i]);
  } else {
    min_d2 = *std::min_element(d2, d2 + n);
  }
  const size_t count = nearest ? order.size() : static_cast<size_t>(n);
  auto image = [&](size_t j) { return nearest ? order[j] : static_cast<Eigen::Index>(j); };
  if (nearest_d2) {
    nearest_d2->resize(count);
    for (size_t j = 0; j < count; ++j) (*nearest_d2)[j] = d2[image(j)];
    std::sort(nearest_d2->begin(), nearest_d2->end());
  }
  t.resize(count);
  w.resize(count);
  for (size_t j = 0; j < count; ++j) t[j] = (d2[image(j)] - min_d2) * inverse_s2;
  search::NegativeExp(t.data(), static_cast<int64_t>(count), w.data());
  double total = 0;
  for (size_t j = 0; j < count; ++j) {
    v[static_cast<size_t>(env_of_[static_cast<size_t>(image(j))])] += w[j];
    total += w[j];
  }
  for (double& x : v) x /= total;
  if (neighbourhood && !Covered(v, min_d2)) std::fill(v.begin(), v.end(), 0.0);
  return v;
}

bool VisualSpace::Covered(const std::vector<double>& share, float nearest_d2) const {
  if (method_.overlap_min_coverage > 0 &&
      std::exp(-nearest_d2 / (kernel_width_ * kernel_width_)) < method_.overlap_min_coverage) {
    return false;
  }
  return method_.overlap_min_peak <= 0 ||
         *std::max_element(share.begin(), share.end()) >= method_.overlap_min_peak;
}

}  // namespace kenning::reasoning
