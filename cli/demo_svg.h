#ifndef KENNING_CLI_DEMO_SVG_H_
#define KENNING_CLI_DEMO_SVG_H_

#include <filesystem>
#include <string>
#include <vector>

#include "base/status.h"
#include "cli/demo_route.h"

namespace kenning::cli {

//! The demo's timeline as a standalone SVG document: P(known) and signed
//! P(competent) over the frames in replay order, asks marked, environment and
//! pass boundaries drawn.
std::string DemoTimelineSvg(const std::vector<DemoFrame>& frames);

//! Writes DemoTimelineSvg to `file`; Internal when it cannot be written.
Status WriteDemoTimelineSvg(const std::vector<DemoFrame>& frames,
                            const std::filesystem::path& file);

}  // namespace kenning::cli

#endif  // KENNING_CLI_DEMO_SVG_H_
