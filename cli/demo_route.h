#ifndef KENNING_CLI_DEMO_ROUTE_H_
#define KENNING_CLI_DEMO_ROUTE_H_

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/status_or.h"
#include "cli/client_status.h"

namespace kenning::cli {

//! One stretch of a drive: `frames` photos of `environment`, and whether the
//! robot is truly competent there (what the simulated human answers).
struct RouteSegment {
  std::string environment;
  int frames = 15;
  bool competent = true;
};

//! A drive, replayed `passes` times (each pass uses photos not used before).
struct Route {
  std::string robot = "demo-robot";
  std::string skill = "default";
  int passes = 2;
  std::vector<RouteSegment> segments;
};

//! Office (competent) then kitchen (not), 15 frames each, two passes.
Route DefaultRoute();

//! Reads {"robot"?, "skill"?, "passes"?, "segments": [{"environment",
//! "frames"?, "competent"}]}; InvalidArgument names the bad field.
StatusOr<Route> LoadRoute(const std::filesystem::path& file);

//! How the replay talks to kenning and plays the human.
struct ReplayOptions {
  std::string url;               //!< the kenning served
  std::filesystem::path images;  //!< one subfolder per environment
  std::string robot_token;
  std::string expert_token;  //!< answers prompts; unused with answer = false
  bool answer = true;        //!< false: wait for a person to answer on the page
  int answer_delay_ms = 0;
  std::FILE* table = stdout;  //!< the per-frame table, a row as each frame is assessed
};

//! One assessed frame.
struct DemoFrame {
  int pass = 1;   //!< 1-based
  int frame = 1;  //!< 1-based within the pass
  std::string environment;
  std::string image;  //!< file name
  bool truth = true;  //!< the route's competence
  double p_known = 0;
  double competence = 0;  //!< signed P(competent), in [-1, 1]
  std::string verdict;
  std::string action;
  bool asked = false;  //!< action ask_human
  int64_t prompt_id = 0;
  //! Not asked, and the verdict is not the truth (an unknown verdict counts).
  bool wrong = false;
};

//! Sends every frame of every pass to POST /v1/assess (raw image body,
//! through clients/cpp) and answers or waits for each prompt raised before
//! the next frame.
StatusOr<std::vector<DemoFrame>> ReplayRoute(const Route& route, const ReplayOptions& options);

//! Asks and wrong verdicts per pass and environment, in route order.
struct DemoSummaryRow {
  int pass = 1;
  std::string environment;
  int frames = 0;
  int asks = 0;
  int wrong = 0;
};

std::vector<DemoSummaryRow> Summarize(const std::vector<DemoFrame>& frames);
void PrintSummary(const std::vector<DemoSummaryRow>& rows, std::FILE* out);
//! {"passes": [{"pass", "asks", "wrong", "frames", "environments": [{"environment",
//! "frames", "asks", "wrong", "first_frame_asked"}]}], "frames": [...]}.
nlohmann::json SummaryJson(const std::vector<DemoSummaryRow>& rows,
                           const std::vector<DemoFrame>& frames);

}  // namespace kenning::cli

#endif  // KENNING_CLI_DEMO_ROUTE_H_
