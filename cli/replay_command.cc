// `kenning replay FILE|FOLDER`: a recording (a video, or a folder of images)
// sent frame by frame to kenning as a robot would send it, against a running
// server or one started in this process; what kenning said of each frame is
// written as a table, CSV, JSON and an SVG timeline.

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/client_status.h"
#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "cli/demo_route.h"
#include "cli/demo_svg.h"
#include "cli/host_defaults.h"
#include "cli/self_started.h"
#include "server/host.h"
#include "vision/frame_source.h"

namespace kenning::cli {
namespace {

using nlohmann::json;

struct ReplayArgs {
  std::string input;
  double fps = 10;
  bool realtime = false;
  int64_t limit = 0;
  std::string url = "http://127.0.0.1:8080";
  std::string token;
  std::string robot, skill, session;
  bool self_start = false;
  server::HostOptions host = BuiltHostOptions();
  bool data_given = false;
  std::string csv, json, svg;
};

// What kenning said of one frame.
struct ReplayedFrame {
  vision::RecordedFrame frame;  // without its image
  std::string action, verdict, decided_by;
  double p_known = 0, competence = 0;
  int64_t prompt_id = 0;
  bool new_prompt = false;
};

StatusOr<ReplayedFrame> Send(const client::Client& kenning, const ReplayArgs& a,
                             vision::RecordedFrame f) {
  json j;
  try {
    j = kenning.AssessImage(f.image, a.session);
  } catch (const client::Error& e) {
    return ClientStatus("assessing " + f.name, e);
  }
  if (!j.is_object() || !j["action"].is_string()) {
    return UnavailableError("assessing " + f.name + ": the answer is not an assessment");
  }
  ReplayedFrame out;
  f.image.clear();
  out.frame = std::move(f);
  out.action = j["action"];
  out.verdict = j["competence"]["verdict"];
  out.decided_by = j["competence"]["source"];
  out.p_known = j["known"]["p"];
  out.competence = j["competence"]["p"];
  if (j.contains("prompt")) {
    out.prompt_id = j["prompt"]["id"];
    out.new_prompt = j["prompt"]["created"];
  }
  return out;
}

// A CSV cell: quoted when it holds a separator, a quote or a line break.
std::string Cell(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

Status WriteCsv(const std::vector<ReplayedFrame>& frames, const std::string& file) {
  std::ofstream out(file);
  out << "frame,time_s,source_frame,name,action,verdict,p_known,competence,decided_by,prompt_id,"
         "new_prompt\n";
  char num[64];
  for (const ReplayedFrame& r : frames) {
    out << r.frame.index << ",";
    std::snprintf(num, sizeof(num), "%.3f", r.frame.time_s);
    out << num << "," << r.frame.source << "," << Cell(r.frame.name) << "," << r.action << ","
        << r.verdict << ",";
    std::snprintf(num, sizeof(num), "%.6g,%.6g", r.p_known, r.competence);
    out << num << "," << r.decided_by << ",";
    if (r.prompt_id != 0) out << r.prompt_id;
    out << "," << (r.new_prompt ? "true" : "false") << "\n";
  }
  out.close();
  if (!out) return InternalError("cannot write " + file);
  return Status::Ok();
}

json ReplayJson(const ReplayArgs& a, const std::vector<ReplayedFrame>& frames) {
  json list = json::array();
  std::map<std::string, int64_t> actions;
  int64_t prompts = 0, changes = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const ReplayedFrame& r = frames[i];
    ++actions[r.action];
    prompts += r.new_prompt ? 1 : 0;
    changes += i > 0 && frames[i - 1].action != r.action ? 1 : 0;
    list.push_back({{"frame", r.frame.index},
                    {"time_s", r.frame.time_s},
                    {"source_frame", r.frame.source},
                    {"name", r.frame.name},
                    {"action", r.action},
                    {"verdict", r.verdict},
                    {"p_known", r.p_known},
                    {"competence", r.competence},
                    {"decided_by", r.decided_by},
                    {"prompt_id", r.prompt_id != 0 ? json(r.prompt_id) : json(nullptr)},
                    {"new_prompt", r.new_prompt}});
  }
  return {{"input", a.input},
          {"fps", a.fps},
          {"robot", a.robot},
          {"skill", a.skill.empty() ? json(nullptr) : json(a.skill)},
          {"session", a.session},
          {"summary",
           {{"frames", frames.size()},
            {"actions", actions},
            {"prompts_raised", prompts},
            {"action_changes", changes}}},
          {"frames", list}};
}

std::vector<DemoFrame> TimelineFrames(const ReplayArgs& a,
                                      const std::vector<ReplayedFrame>& frames) {
  std::vector<DemoFrame> out;
  for (const ReplayedFrame& r : frames) {
    DemoFrame d;
    d.frame = static_cast<int>(r.frame.index) + 1;
    d.environment = std::filesystem::path(a.input).filename().string();
    d.image = r.frame.name;
    d.p_known = r.p_known;
    d.competence = r.competence;
    d.verdict = r.verdict;
    d.action = r.action;
    d.asked = r.action == "ask_human";
    d.prompt_id = r.prompt_id;
    out.push_back(std::move(d));
  }
  return out;
}

void Run(ReplayArgs& a) {
  signal(SIGPIPE, SIG_IGN);
  auto source = vision::FrameSource::Open(a.input, a.fps);
  if (!source.ok()) Fail(source.status());
  if (a.limit < 0) Fail(InvalidArgumentError("--limit must be 0 (all frames) or more"));
  SelfStarted self;
  if (a.self_start) {
    if (a.robot.empty()) a.robot = "replay";
    Status started = self.Start(a.host, a.data_given, a.robot);
    if (!started.ok()) Fail(started);
    a.url = self.url();
    a.token = self.robot_token();
    std::fprintf(stderr, "kenning: replay server on %s/ (data: %s)\n", a.url.c_str(),
                 self.data_dir().c_str());
  } else if (a.token.empty()) {
    Fail(InvalidArgumentError("--token (a robot token) is needed with --url; or --self-start"));
  }
  client::ClientOptions options;
  options.url = a.url;
  options.token = a.token;
  options.skill = a.skill;
  if (a.robot.empty()) {  // the robot the token speaks for
    try {
      a.robot = client::Client(options).Call("GET", "/v1/whoami").value("name", "");
    } catch (const client::Error& e) {
      Fail(ClientStatus("reading the token's robot", e));
    }
  }
  options.robot = a.robot;
  const client::Client kenning(options);
  if (a.session.empty()) a.session = std::filesystem::path(a.input).filename().string();

  std::printf("%6s %9s  %-18s %-10s %8s %8s  %s\n", "frame", "time_s", "action", "verdict",
              "P(known)", "compet.", "prompt");
  std::vector<ReplayedFrame> frames;
  const auto start = std::chrono::steady_clock::now();
  while (a.limit == 0 || static_cast<int64_t>(frames.size()) < a.limit) {
    auto next = (*source)->Next();
    if (!next.ok()) Fail(next.status());
    if (!next->has_value()) break;
    if (a.realtime) {
      std::this_thread::sleep_until(start + std::chrono::duration<double>((*next)->time_s));
    }
    auto replayed = Send(kenning, a, std::move(**next));
    if (!replayed.ok()) Fail(replayed.status());
    const ReplayedFrame& r = *replayed;
    std::string prompt = r.prompt_id == 0 ? "" : std::to_string(r.prompt_id);
    if (r.new_prompt) prompt += " (new)";
    std::printf("%6lld %9.3f  %-18s %-10s %8.3f %8.3f  %s\n", static_cast<long long>(r.frame.index),
                r.frame.time_s, r.action.c_str(), r.verdict.c_str(), r.p_known, r.competence,
                prompt.c_str());
    frames.push_back(*std::move(replayed));
  }
  const json result = ReplayJson(a, frames);  // the summary printed and the --json file
  std::printf("summary: %s\n", result["summary"].dump().c_str());
  std::fflush(stdout);
  if (!a.csv.empty()) {
    Status written = WriteCsv(frames, a.csv);
    if (!written.ok()) Fail(written);
    std::fprintf(stderr, "kenning: wrote %s\n", a.csv.c_str());
  }
  if (!a.json.empty()) {
    std::ofstream out(a.json);
    out << result.dump(2) << "\n";
    out.close();
    if (!out) Fail(InternalError("cannot write " + a.json));
    std::fprintf(stderr, "kenning: wrote %s\n", a.json.c_str());
  }
  if (!a.svg.empty()) {
    TimelineSvgOptions style;
    style.title = "kenning replay of " + std::filesystem::path(a.input).filename().string() +
                  ": P(known) and signed P(competent) per frame";
    style.label_truth = false;
    Status written = WriteDemoTimelineSvg(TimelineFrames(a, frames), a.svg, style);
    if (!written.ok()) Fail(written);
    std::fprintf(stderr, "kenning: wrote %s\n", a.svg.c_str());
  }
}

const CommandRegistration kReplay(Command("replay").order, [](CLI::App& root) {
  auto args = std::make_shared<ReplayArgs>();
  server::HostOptions& h = args->host;
  CLI::App* cmd = AddCommand(root, "replay");
  cmd->add_option("input", args->input, "A video file (MP4, AVI, MKV, ...) or a folder of images")
      ->required();
  cmd->add_option("--fps", args->fps,
                  "Frames per second taken from a video, or the rate of a folder's images")
      ->capture_default_str();
  cmd->add_flag("--realtime", args->realtime,
                "Send each frame at its time in the recording (default: as fast as answered)");
  cmd->add_option("--limit", args->limit, "Send at most this many frames (0: all)")
      ->capture_default_str();
  cmd->add_option("--url", args->url, "A running kenning")->capture_default_str();
  cmd->add_option("--token", args->token, "Robot token (with --url)")->envname("KENNING_TOKEN");
  cmd->add_option("--robot", args->robot,
                  "The robot's name (default: the token's; with --self-start 'replay')");
  cmd->add_option("--skill", args->skill, "The skill assessed (default: the default skill)");
  cmd->add_option("--session", args->session, "The drive's session (default: the input's name)");
  AddSelfStartOptions(cmd, &h, &args->self_start, &args->data_given);
  cmd->add_option("--csv", args->csv, "Write one row per frame as CSV");
  cmd->add_option("--json", args->json, "Write the frames and a summary as JSON");
  cmd->add_option("--svg", args->svg, "Write the timeline plot as SVG");
  cmd->callback([args] { Run(*args); });
});

}  // namespace
}  // namespace kenning::cli
