#ifndef KENNING_CLI_DEMO_SVG_H_
#define KENNING_CLI_DEMO_SVG_H_

#include <filesystem>
#include <string>
#include <vector>

#include "base/status.h"
#include "cli/demo_route.h"

namespace kenning::cli {

struct TimelineSvgOptions {
  std::string title = "kenning demo: P(known) and signed P(competent) per frame";
  //! Label each environment stretch with the route's truth ("(competent)" or
  //! "(not)"); a recording has none.
  bool label_truth = true;
};

//! The timeline as a standalone SVG document: P(known) and signed
//! P(competent) over the frames in replay order, asks marked, environment and
//! pass boundaries drawn.
std::string DemoTimelineSvg(const std::vector<DemoFrame>& frames,
                            const TimelineSvgOptions& options = {});

//! Writes DemoTimelineSvg to `file`; Internal when it cannot be written.
Status WriteDemoTimelineSvg(const std::vector<DemoFrame>& frames, const std::filesystem::path& file,
                            const TimelineSvgOptions& options = {});

}  // namespace kenning::cli

#endif  // KENNING_CLI_DEMO_SVG_H_
