// `kenning demo`: replays a robot drive (the paper's section 5) against a
// running kenning or one started in this process, playing the human expert.

#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "base/paths.h"
#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "cli/demo_route.h"
#include "cli/demo_svg.h"
#include "cli/host_defaults.h"
#include "cli/self_started.h"
#include "server/host.h"

namespace kenning::cli {
namespace {

struct DemoArgs {
  std::string url = "http://127.0.0.1:8080";
  std::string token;
  std::string expert_token;
  bool self_start = false;
  server::HostOptions host = BuiltHostOptions();
  bool data_given = false;
  std::string route_file;
  std::string images;
  int answer_delay_ms = 0;
  bool no_answer = false;
  std::string svg;
  std::string json;
};

void Run(DemoArgs& a) {
  signal(SIGPIPE, SIG_IGN);
  Route route = DefaultRoute();
  if (!a.route_file.empty()) {
    auto loaded = LoadRoute(a.route_file);
    if (!loaded.ok()) Fail(loaded.status());
    route = *loaded;
  }
  if (a.answer_delay_ms < 0) Fail(InvalidArgumentError("--answer-delay must be 0 or more (ms)"));
  ReplayOptions o;
  if (a.images.empty()) {
    auto found = FindSharedData("datasets/scene15/test");
    if (!found) {
      Fail(
          NotFoundError("no shared scene15 test split (datasets/scene15/test); pass --images DIR"));
    }
    o.images = *found;
  } else {
    o.images = a.images;
  }
  SelfStarted self;
  if (a.self_start) {
    Status started = self.Start(a.host, a.data_given, route.robot);
    if (!started.ok()) Fail(started);
    a.token = self.robot_token();
    a.expert_token = self.expert_token();
    a.url = self.url();
    std::fprintf(stderr, "kenning: demo server on %s/ (data: %s)\n", a.url.c_str(),
                 self.data_dir().c_str());
    if (a.no_answer) {
      std::fprintf(stderr, "kenning: sign in on the page with the expert token %s\n",
                   a.expert_token.c_str());
    }
  } else if (a.token.empty() || (a.expert_token.empty() && !a.no_answer)) {
    Fail(InvalidArgumentError(
        "--token (a robot token) and --expert-token (or --no-answer) are needed with --url; "
        "or use --self-start"));
  }
  o.robot_token = a.token;
  o.expert_token = a.expert_token;
  o.answer = !a.no_answer;
  o.answer_delay_ms = a.answer_delay_ms;
  o.url = a.url;
  auto frames = ReplayRoute(route, o);
  if (!frames.ok()) Fail(frames.status());
  const std::vector<DemoSummaryRow> rows = Summarize(*frames);
  PrintSummary(rows, stdout);
  std::fflush(stdout);
  if (!a.svg.empty()) {
    Status written = WriteDemoTimelineSvg(*frames, a.svg);
    if (!written.ok()) Fail(written);
    std::fprintf(stderr, "kenning: wrote %s\n", a.svg.c_str());
  }
  if (!a.json.empty()) {
    std::ofstream out(a.json);
    out << SummaryJson(rows, *frames).dump(2) << "\n";
    out.close();
    if (!out) Fail(InternalError("cannot write " + a.json));
    std::fprintf(stderr, "kenning: wrote %s\n", a.json.c_str());
  }
}

const CommandRegistration kDemo(Command("demo").order, [](CLI::App& root) {
  auto args = std::make_shared<DemoArgs>();
  server::HostOptions& h = args->host;
  CLI::App* cmd = AddCommand(root, "demo");
  cmd->add_option("--url", args->url, "A running kenning")->capture_default_str();
  cmd->add_option("--token", args->token, "Robot token (with --url)")->envname("KENNING_TOKEN");
  cmd->add_option("--expert-token", args->expert_token,
                  "Expert token the simulated human answers prompts with (with --url)")
      ->envname("KENNING_EXPERT_TOKEN");
  AddSelfStartOptions(cmd, &h, &args->self_start, &args->data_given);
  cmd->add_option("--route", args->route_file,
                  "Route JSON {robot, passes, segments: [{environment, frames, competent}]}; "
                  "default: office (competent) then kitchen (not), 15 frames, 2 passes");
  cmd->add_option("--images", args->images,
                  "Photo folder, one subfolder per environment (default: shared scene15 test)");
  cmd->add_option("--answer-delay", args->answer_delay_ms,
                  "Milliseconds the simulated human takes to answer")
      ->capture_default_str();
  cmd->add_flag("--no-answer", args->no_answer,
                "Do not answer prompts; wait for a person to answer them on the page");
  cmd->add_option("--svg", args->svg, "Write the timeline plot as SVG");
  cmd->add_option("--json", args->json, "Write the summary and frames as JSON");
  cmd->callback([args] { Run(*args); });
});

}  // namespace
}  // namespace kenning::cli
