#ifndef KENNING_SEARCH_NORMALIZATION_H_
#define KENNING_SEARCH_NORMALIZATION_H_

#include <cstdint>

#include "base/status_or.h"
#include "search/types.h"

namespace kenning::search {

//! The mean Euclidean distance over pairs of distinct rows.
struct MeanDistanceEstimate {
  double mean = 0;
  double standard_error = 0;  //!< 0 when exact
  int64_t pairs = 0;          //!< pairs used (all n(n−1)/2 when exact)
  bool exact = false;
};

struct MeanDistanceOptions {
  //! Up to this many rows every pair is used (O(n²·d), blocked GEMM);
  //! above it, `sample_pairs` uniformly random pairs of distinct rows.
  int64_t exact_limit = 5000;
  int64_t sample_pairs = 200'000;
  uint64_t seed = 0x6b656e6e696e67;  //!< fixed: the same set gives the same estimate
};

//! Mean pairwise distance of the rows of `x`, exact or sampled (with the
//! standard error s/√pairs of the sample mean). InvalidArgument for fewer than
//! 2 rows or NaN/Inf values.
StatusOr<MeanDistanceEstimate> MeanPairwiseDistance(const Matrix& x,
                                                    const MeanDistanceOptions& options = {});

//! Scales `x` in place so that its mean pairwise distance is 1 (the space
//! normalisation of paper section 4) and returns the estimate used (the
//! scale factor is 1 / estimate.mean). FailedPrecondition when every row is
//! identical (mean distance 0).
StatusOr<MeanDistanceEstimate> NormalizeToUnitMeanDistance(Matrix& x,
                                                           const MeanDistanceOptions& options = {});

}  // namespace kenning::search

#endif  // KENNING_SEARCH_NORMALIZATION_H_
