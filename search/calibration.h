#ifndef KENNING_SEARCH_CALIBRATION_H_
#define KENNING_SEARCH_CALIBRATION_H_

#include <span>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "search/types.h"

namespace kenning::search {

//! Quantiles use linear interpolation between order statistics (the
//! "type 7" rule, numpy's default): q(p) = x[floor(h)] + (h − floor(h)) ·
//! (x[floor(h)+1] − x[floor(h)]), h = (n − 1) p, x sorted.
struct DistanceSummary {
  int64_t n = 0;
  double mean = 0, min = 0, p10 = 0, p25 = 0, median = 0, p75 = 0, p90 = 0, max = 0;
};

//! Equal-width bins over [lo, hi]; the last bin includes hi.
struct Histogram {
  double lo = 0, hi = 0;
  std::vector<int64_t> counts;
};

//! The kernel-width calibration of paper section 3.2, with what is needed to
//! reproduce it.
struct CalibrationReport {
  int64_t n = 0;              //!< reference images
  DistanceSummary distances;  //!< of d(E), Euclidean (not squared)
  double s_star = 0;          //!< kernel width S*, same units as d
  double tolerance = 0;       //!< |S* − exact root| ≤ tolerance
  int iterations = 0;         //!< bisection steps
  std::string embedder_name, embedder_version, dataset;
  std::string date_utc;  //!< ISO 8601, e.g. "2024-05-01T12:00:00Z"
  Histogram histogram;   //!< of d(E)
};

//! Solves mean_i exp(−d_i² / S²) = target for S by bisection. The left side
//! increases strictly with S from (share of d_i = 0) at S → 0 to 1 at S → ∞,
//! so a root exists and is unique iff that share is below `target`.
//! Stops when the bracket is narrower than relative_tolerance · S.
//! InvalidArgument for no distances, a negative or non-finite distance, or
//! target outside (0, 1); FailedPrecondition when every distance is zero or
//! the zero share reaches the target (too many exact duplicates).
struct KernelWidthSolution {
  double s = 0;
  double tolerance = 0;
  int iterations = 0;
};
StatusOr<KernelWidthSolution> SolveKernelWidth(std::span<const double> distances,
                                               double target = 0.5,
                                               double relative_tolerance = 1e-10);

StatusOr<DistanceSummary> Summarize(std::span<const double> values);
Histogram MakeHistogram(std::span<const double> values, int bins);

struct CalibrationOptions {
  std::string embedder_name, embedder_version, dataset;
  std::string date_utc;  //!< empty: now
  int histogram_bins = 20;
  int threads = 0;  //!< for the kNN; 0 = all hardware threads
};

//! d(E) = Euclidean distance of each row of `embeddings` (one reference image
//! each) to its nearest other row (exact kNN), then S* for target 0.5 and the
//! report. InvalidArgument for an empty set or NaN/Inf values;
//! FailedPrecondition for one image (no nearest other) or all d(E) = 0.
StatusOr<CalibrationReport> Calibrate(const Matrix& embeddings, const CalibrationOptions& options);

//! Nearest-other-row Euclidean distances (the d(E) of Calibrate).
StatusOr<std::vector<double>> NearestOtherDistances(const Matrix& embeddings, int threads = 0);

//! A human-readable multi-line report (with a text histogram).
std::string CalibrationReportText(const CalibrationReport& report);
//! The report as a JSON object text (for --json and the page).
std::string CalibrationReportJson(const CalibrationReport& report);

}  // namespace kenning::search

#endif  // KENNING_SEARCH_CALIBRATION_H_
