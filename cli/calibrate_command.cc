// `kenning calibrate`: the kernel width S* of a reference set (paper 3.2).

#include <cstdio>
#include <memory>
#include <string>

#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "references/reference_set.h"
#include "search/calibration.h"

namespace kenning::cli {
namespace {

struct CalibrateOptions {
  std::string file;
  bool json = false;
  bool l2 = false;
  int bins = 20;
  int threads = 0;
};

void RunCalibrate(const CalibrateOptions& o) {
  StatusOr<references::ReferenceSet> set = references::LoadReferenceSet(o.file);
  if (!set.ok()) Fail(set.status());
  search::Matrix x = set->Stacked();
  if (o.l2) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      float norm = x.row(i).norm();
      if (norm > 0) x.row(i) /= norm;
    }
  }
  search::CalibrationOptions options;
  options.embedder_name = set->embedder_name;
  options.embedder_version = set->embedder_version + (o.l2 ? " (L2-normalised)" : "");
  options.dataset = set->dataset;
  options.histogram_bins = o.bins;
  options.threads = o.threads;
  StatusOr<search::CalibrationReport> report = search::Calibrate(x, options);
  if (!report.ok()) Fail(report.status().WithContext(o.file));
  std::printf("%s", (o.json ? search::CalibrationReportJson(*report) + "\n"
                            : search::CalibrationReportText(*report))
                        .c_str());
}

static CommandRegistration reg(Command("calibrate").order, [](CLI::App& root) {
  auto o = std::make_shared<CalibrateOptions>();
  auto* sub = AddCommand(root, "calibrate");
  sub->add_option("references", o->file, "Reference file (kenning references build)")->required();
  sub->add_flag("--json", o->json, "Print the report as JSON");
  sub->add_flag("--l2", o->l2, "L2-normalise every embedding first");
  sub->add_option("--bins", o->bins, "Histogram bins (default 20)");
  sub->add_option("--threads", o->threads, "Threads for the kNN (default: all cores)");
  sub->callback([o] { RunCalibrate(*o); });
});

}  // namespace
}  // namespace kenning::cli
