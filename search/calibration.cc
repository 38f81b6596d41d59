#include "search/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ctime>

#include <nlohmann/json.hpp>

#include "base/utc_time.h"
#include "search/knn.h"

namespace kenning::search {
namespace {

double MeanKernel(std::span<const double> d, double s) {
  double sum = 0;
  for (double x : d) sum += std::exp(-(x * x) / (s * s));
  return sum / static_cast<double>(d.size());
}

double Quantile(const std::vector<double>& sorted, double p) {
  double h = (static_cast<double>(sorted.size()) - 1) * p;
  size_t lo = static_cast<size_t>(std::floor(h));
  size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

// Appends printf-style text (a line of at most 255 bytes); the attribute
// lets the compiler check each format against its arguments.
__attribute__((format(printf, 2, 3))) void AppendF(std::string* out, const char* fmt, ...) {
  char line[256];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(line, sizeof line, fmt, args);
  va_end(args);
  *out += line;
}

}  // namespace

StatusOr<KernelWidthSolution> SolveKernelWidth(std::span<const double> d, double target,
                                               double relative_tolerance) {
  if (d.empty()) return InvalidArgumentError("no distances to calibrate on");
  if (!(target > 0 && target < 1)) {
    return InvalidArgumentError("target must be in (0, 1), got " + std::to_string(target));
  }
  double max_d = 0;
  int64_t zeros = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    if (!std::isfinite(d[i]) || d[i] < 0) {
      return InvalidArgumentError("distance " + std::to_string(i) + " is " + std::to_string(d[i]) +
                                  "; distances must be finite and >= 0");
    }
    max_d = std::max(max_d, d[i]);
    zeros += d[i] == 0;
  }
  if (max_d == 0) {
    return FailedPreconditionError(
        "every nearest-neighbour distance is zero (all reference images are duplicates); "
        "no kernel width can be calibrated");
  }
  double zero_share = static_cast<double>(zeros) / static_cast<double>(d.size());
  if (zero_share >= target) {
    return FailedPreconditionError(std::to_string(zeros) + " of " + std::to_string(d.size()) +
                                   " reference images have an exact duplicate, so the mean "
                                   "kernel never falls to the target; remove the duplicates");
  }
  // f(lo) < target <= f(hi): f(0+) = zero_share < target, and at
  // S = 10 · max d every term is >= exp(−0.01) > target for target < 0.99.
  double lo = 0, hi = 10 * max_d;
  while (MeanKernel(d, hi) < target) hi *= 2;
  KernelWidthSolution s;
  while (hi - lo > relative_tolerance * hi) {
    double mid = 0.5 * (lo + hi);
    if (MeanKernel(d, mid) < target) {
      lo = mid;
    } else {
      hi = mid;
    }
    ++s.iterations;
  }
  s.s = 0.5 * (lo + hi);
  s.tolerance = 0.5 * (hi - lo);
  return s;
}

StatusOr<DistanceSummary> Summarize(std::span<const double> values) {
  if (values.empty()) return InvalidArgumentError("no values to summarize");
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  DistanceSummary s;
  s.n = static_cast<int64_t>(sorted.size());
  double sum = 0;
  for (double v : sorted) sum += v;
  s.mean = sum / static_cast<double>(sorted.size());
  s.min = sorted.front();
  s.max = sorted.back();
  s.p10 = Quantile(sorted, 0.10);
  s.p25 = Quantile(sorted, 0.25);
  s.median = Quantile(sorted, 0.50);
  s.p75 = Quantile(sorted, 0.75);
  s.p90 = Quantile(sorted, 0.90);
  return s;
}

Histogram MakeHistogram(std::span<const double> values, int bins) {
  Histogram h;
  bins = std::max(bins, 1);
  h.counts.assign(bins, 0);
  if (values.empty()) return h;
  h.lo = *std::min_element(values.begin(), values.end());
  h.hi = *std::max_element(values.begin(), values.end());
  double width = (h.hi - h.lo) / bins;
  for (double v : values) {
    int b = width > 0 ? static_cast<int>((v - h.lo) / width) : 0;
    ++h.counts[std::clamp(b, 0, bins - 1)];
  }
  return h;
}

StatusOr<std::vector<double>> NearestOtherDistances(const Matrix& embeddings, int threads) {
  if (embeddings.rows() == 0) {
    return InvalidArgumentError("the reference set is empty; build or import references first");
  }
  if (embeddings.rows() == 1) {
    return FailedPreconditionError(
        "the reference set has one image, which has no nearest other image; calibration needs "
        "at least 2");
  }
  KENNING_ASSIGN_OR_RETURN(ExactKnnIndex index, ExactKnnIndex::Create(embeddings));
  KENNING_ASSIGN_OR_RETURN(KnnResult knn, index.SearchSelf(1, threads));
  std::vector<double> d(embeddings.rows());
  for (Eigen::Index i = 0; i < embeddings.rows(); ++i) {
    d[i] = std::sqrt(static_cast<double>(knn.squared_distances(i, 0)));
  }
  return d;
}

StatusOr<CalibrationReport> Calibrate(const Matrix& embeddings, const CalibrationOptions& options) {
  KENNING_ASSIGN_OR_RETURN(std::vector<double> d,
                           NearestOtherDistances(embeddings, options.threads));
  KENNING_ASSIGN_OR_RETURN(KernelWidthSolution solution, SolveKernelWidth(d));
  CalibrationReport r;
  r.n = static_cast<int64_t>(d.size());
  KENNING_ASSIGN_OR_RETURN(r.distances, Summarize(d));
  r.s_star = solution.s;
  r.tolerance = solution.tolerance;
  r.iterations = solution.iterations;
  r.embedder_name = options.embedder_name;
  r.embedder_version = options.embedder_version;
  r.dataset = options.dataset;
  r.date_utc = options.date_utc.empty() ? FormatUtcSeconds(std::time(nullptr)) : options.date_utc;
  r.histogram = MakeHistogram(d, options.histogram_bins);
  return r;
}

std::string CalibrationReportText(const CalibrationReport& r) {
  std::string out;
  AppendF(&out, "data set        %s\n", r.dataset.c_str());
  AppendF(&out, "embedder        %s (%s)\n", r.embedder_name.c_str(), r.embedder_version.c_str());
  AppendF(&out, "date (UTC)      %s\n", r.date_utc.c_str());
  AppendF(&out, "images n        %lld\n", static_cast<long long>(r.n));
  const DistanceSummary& d = r.distances;
  AppendF(&out, "d(E) mean       %.6g\n", d.mean);
  AppendF(
      &out,
      "d(E) quantiles  min %.6g  p10 %.6g  p25 %.6g  median %.6g  p75 %.6g  p90 %.6g  max %.6g\n",
      d.min, d.p10, d.p25, d.median, d.p75, d.p90, d.max);
  AppendF(
      &out,
      "S*              %.9g  (mean exp(-d^2/S*^2) = 0.5; bisection, |error| <= %.2g, %d steps)\n",
      r.s_star, r.tolerance, r.iterations);
  AppendF(&out, "histogram of d(E):\n");
  int64_t peak = 1;
  for (int64_t c : r.histogram.counts) peak = std::max(peak, c);
  const int bins = static_cast<int>(r.histogram.counts.size());
  const double width = bins > 0 ? (r.histogram.hi - r.histogram.lo) / bins : 0;
  for (int b = 0; b < bins; ++b) {
    int64_t c = r.histogram.counts[b];
    AppendF(&out, "  %10.4g - %-10.4g %6lld %s\n", r.histogram.lo + b * width,
            r.histogram.lo + (b + 1) * width, static_cast<long long>(c),
            std::string(static_cast<size_t>(40 * c / peak), '#').c_str());
  }
  return out;
}

std::string CalibrationReportJson(const CalibrationReport& r) {
  const DistanceSummary& d = r.distances;
  nlohmann::json j = {
      {"n", r.n},
      {"s_star", r.s_star},
      {"tolerance", r.tolerance},
      {"iterations", r.iterations},
      {"embedder", {{"name", r.embedder_name}, {"version", r.embedder_version}}},
      {"dataset", r.dataset},
      {"date_utc", r.date_utc},
      {"distances",
       {{"mean", d.mean},
        {"min", d.min},
        {"p10", d.p10},
        {"p25", d.p25},
        {"median", d.median},
        {"p75", d.p75},
        {"p90", d.p90},
        {"max", d.max}}},
      {"histogram",
       {{"lo", r.histogram.lo}, {"hi", r.histogram.hi}, {"counts", r.histogram.counts}}},
  };
  return j.dump(2);
}

}  // namespace kenning::search
