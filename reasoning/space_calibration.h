#ifndef KENNING_REASONING_SPACE_CALIBRATION_H_
#define KENNING_REASONING_SPACE_CALIBRATION_H_

#include "base/status_or.h"
#include "embeddings/types.h"

namespace kenning {

//! Mean Euclidean distance over all pairs of rows of `x` (n ≥ 2), exact.
//! InvalidArgument for fewer than two rows or non-finite values.
StatusOr<double> MeanPairwiseDistance(const Matrix& x);

//! S* of paper section 3.2 for the rows of `x`: the width for which the mean
//! over rows of exp(−d²/S²) is 0.5, d the distance to the nearest other row.
StatusOr<double> CalibratedKernelWidth(const Matrix& x);

}  // namespace kenning

#endif  // KENNING_REASONING_SPACE_CALIBRATION_H_
