#include "reasoning/reference_frames.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "search/knn.h"

namespace kenning::reasoning {
namespace {

// Softmax of −d²/width² over the images other than `self`, summed per
// environment.
std::vector<double> LeaveOneOutShare(const float* d2, Eigen::Index n, Eigen::Index self,
                                     const std::vector<int>& env_of, size_t environments,
                                     double width) {
  double nearest = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < n; ++j) {
    if (j != self) nearest = std::min(nearest, static_cast<double>(d2[j]));
  }
  std::vector<double> share(environments, 0.0);
  double total = 0;
  const double inverse = 1.0 / (width * width);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (j == self) continue;
    const double w = std::exp(-(d2[j] - nearest) * inverse);
    share[static_cast<size_t>(env_of[static_cast<size_t>(j)])] += w;
    total += w;
  }
  for (double& x : share) x /= total;
  return share;
}

}  // namespace

ReferenceFrames ReferenceFrames::Build(const VisualSpace& visual) {
  ReferenceFrames out;
  const search::Matrix& images = visual.images();
  const std::vector<int>& env_of = visual.image_environment();
  const size_t envs = visual.environment_count();
  const Eigen::Index n = images.rows();
  const MethodConfig& method = visual.method();
  out.environment = env_of;
  out.images_per_environment.assign(envs, 0);
  for (int e : env_of) ++out.images_per_environment[static_cast<size_t>(e)];
  search::Matrix prototypes = search::Matrix::Zero(static_cast<Eigen::Index>(envs), images.cols());
  for (Eigen::Index i = 0; i < n; ++i)
    prototypes.row(env_of[static_cast<size_t>(i)]) += images.row(i);
  for (size_t e = 0; e < envs; ++e) {
    prototypes.row(static_cast<Eigen::Index>(e)) /=
        static_cast<float>(std::max<int64_t>(out.images_per_environment[e], 1));
  }
  constexpr Eigen::Index kBlock = 512;
  for (Eigen::Index start = 0; start < n; start += kBlock) {
    const Eigen::Index rows = std::min(kBlock, n - start);
    const search::Matrix block = images.middleRows(start, rows);
    const search::Matrix d2 =
        search::PairwiseSquaredDistances(block, images);  // rows × N, row-major
    const search::Matrix to_prototypes = search::PairwiseSquaredDistances(block, prototypes);
    for (Eigen::Index r = 0; r < rows; ++r) {
      const Eigen::Index self = start + r;
      if (method.visual == VisualRelatedness::kPrototypeKernel) {
        std::vector<double> v(envs);
        for (size_t e = 0; e < envs; ++e) {
          v[e] = std::exp(-static_cast<double>(to_prototypes(r, static_cast<Eigen::Index>(e))));
        }
        out.relatedness.push_back(std::move(v));
      } else {
        out.relatedness.push_back(
            LeaveOneOutShare(d2.row(r).data(), n, self, env_of, envs, visual.kernel_width()));
      }
      if (method.fit_share_width) {
        out.membership.push_back(
            LeaveOneOutShare(d2.row(r).data(), n, self, env_of, envs, visual.share_width()));
      }
    }
  }
  return out;
}

std::shared_ptr<const ReferenceFrames> ReferenceFrames::For(
    const std::shared_ptr<const VisualSpace>& visual) {
  static std::mutex mu;
  static std::weak_ptr<const VisualSpace> last_space;
  static std::shared_ptr<const ReferenceFrames> last_frames;
  std::lock_guard<std::mutex> lock(mu);
  if (last_frames && last_space.lock() == visual) return last_frames;
  last_frames = std::make_shared<const ReferenceFrames>(Build(*visual));
  last_space = visual;
  return last_frames;
}

}  // namespace kenning::reasoning
