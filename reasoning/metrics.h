#ifndef KENNING_REASONING_METRICS_H_
#define KENNING_REASONING_METRICS_H_

#include <cstddef>
#include <vector>

#include "base/status_or.h"

namespace kenning::reasoning {

//! Area under the ROC curve of `scores` for separating positives (label true)
//! from negatives: the probability that a random positive scores above a
//! random negative, ties counting one half (Mann–Whitney U / (n+ n−)).
//! InvalidArgument when sizes differ or either class is empty.
StatusOr<double> Auroc(const std::vector<double>& scores, const std::vector<bool>& positive);

//! False-positive rate at the smallest threshold that accepts at least 95%
//! of the positives (score >= threshold counts as accepted).
StatusOr<double> FprAtTpr(const std::vector<double>& scores, const std::vector<bool>& positive,
                          double tpr = 0.95);

//! Expected calibration error of probabilities `p` (in [0, 1]) against binary
//! outcomes: `bins` equal-width bins, sum over bins of |mean p − frequency| ×
//! (bin size / n).
StatusOr<double> ExpectedCalibrationError(const std::vector<double>& p,
                                          const std::vector<bool>& outcome, int bins = 10);

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_METRICS_H_
