#include "cli/demo_route.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "base/paths.h"
#include "vision/image_decoder.h"

namespace kenning::cli {
namespace {

using nlohmann::json;

// The photos of one environment, sorted by name.
StatusOr<std::vector<std::filesystem::path>> Photos(const std::filesystem::path& dir) {
  std::error_code ec;
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (vision::IsImageFileName(entry.path())) out.push_back(entry.path());
  }
  if (ec || out.empty()) {
    return NotFoundError("no .jpg/.png photos in " + dir.string() +
                         " (--images needs one subfolder per route environment)");
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Plays the human for one prompt: answers it with the route's truth, or
// waits until a person has answered it on the page.
Status HandlePrompt(int64_t id, bool truth, const ReplayOptions& o, const client::Client& robot,
                    const client::Client& expert) {
  try {
    if (o.answer) {
      if (o.answer_delay_ms > 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(o.answer_delay_ms));
      expert.Answer(id, truth, "kenning demo: simulated human");
      return Status::Ok();
    }
    std::fprintf(stderr, "kenning: waiting for an answer to prompt %lld on the page\n",
                 static_cast<long long>(id));
    while (robot.WaitForAnswer(id, std::chrono::hours(1)).value("status", "") != "answered") {
    }
    return Status::Ok();
  } catch (const client::Error& e) {
    if (o.answer && e.status() == 409) return Status::Ok();  // already answered (on the page)
    return ClientStatus("prompt " + std::to_string(id), e);
  }
}

void PrintRow(const DemoFrame& f, std::FILE* out) {
  if (out == nullptr) return;
  std::fprintf(out, "%4d %5d  %-12s %7.3f %+9.3f  %-12s %-18s %s\n", f.pass, f.frame,
               f.environment.c_str(), f.p_known, f.competence, f.verdict.c_str(), f.action.c_str(),
               f.asked ? "asked" : "-");
  std::fflush(out);
}

}  // namespace

Route DefaultRoute() {
  Route r;
  r.segments = {{"office", 15, true}, {"kitchen", 15, false}};
  return r;
}

StatusOr<Route> LoadRoute(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return NotFoundError("cannot read the route file " + file.string());
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  const std::string where = "route file " + file.string() + ": ";
  if (!j.is_object()) return InvalidArgumentError(where + "not a JSON object");
  Route r;
  try {
    r.robot = j.value("robot", r.robot);
    r.skill = j.value("skill", r.skill);
    r.passes = j.value("passes", r.passes);
    if (!j.contains("segments") || !j["segments"].is_array() || j["segments"].empty()) {
      return InvalidArgumentError(where + "\"segments\" must be a non-empty array");
    }
    for (const json& s : j["segments"]) {
      if (!s.is_object() || !s.contains("environment") || !s.contains("competent")) {
        return InvalidArgumentError(where + "each segment needs \"environment\" and \"competent\"");
      }
      RouteSegment seg;
      seg.environment = s["environment"].get<std::string>();
      seg.frames = s.value("frames", seg.frames);
      seg.competent = s["competent"].get<bool>();
      if (seg.frames < 1) return InvalidArgumentError(where + "\"frames\" must be 1 or more");
      r.segments.push_back(seg);
    }
  } catch (const json::exception& e) {
    return InvalidArgumentError(where + e.what());
  }
  if (r.passes < 1) return InvalidArgumentError(where + "\"passes\" must be 1 or more");
  if (r.robot.empty()) return InvalidArgumentError(where + "\"robot\" must not be empty");
  return r;
}

StatusOr<std::vector<DemoFrame>> ReplayRoute(const Route& route, const ReplayOptions& o) {
  client::ClientOptions as_robot;
  as_robot.url = o.url;
  as_robot.token = o.robot_token;
  as_robot.robot = route.robot;
  as_robot.skill = route.skill;
  const client::Client robot(as_robot);
  client::ClientOptions as_expert;
  as_expert.url = o.url;
  as_expert.token = o.expert_token;
  const client::Client expert(as_expert);
  std::map<std::string, std::vector<std::filesystem::path>> photos;
  std::map<std::string, size_t> next;  // per environment: the next unused photo
  for (const RouteSegment& s : route.segments) {
    if (photos.count(s.environment)) continue;
    KENNING_ASSIGN_OR_RETURN(photos[s.environment], Photos(o.images / s.environment));
  }
  if (o.table != nullptr) {
    std::fprintf(o.table, "pass frame  %-12s %7s %9s  %-12s %-18s %s\n", "environment", "P(known)",
                 "P(comp.)", "verdict", "action", "asked?");
  }
  std::vector<DemoFrame> frames;
  for (int pass = 1; pass <= route.passes; ++pass) {
    const std::string session = "demo-pass-" + std::to_string(pass);
    int in_pass = 0;
    for (const RouteSegment& s : route.segments) {
      const auto& list = photos[s.environment];
      for (int i = 0; i < s.frames; ++i) {
        size_t& k = next[s.environment];
        if (k == list.size()) {
          std::fprintf(stderr, "kenning: %s: all %zu photos used; reusing them\n",
                       s.environment.c_str(), list.size());
        }
        const std::filesystem::path& photo = list[k++ % list.size()];
        json j;
        try {
          j = robot.AssessImage(ReadFileBytes(photo), session);
        } catch (const client::Error& e) {
          return ClientStatus("assessing " + photo.string(), e);
        }
        DemoFrame f;
        f.pass = pass;
        f.frame = ++in_pass;
        f.environment = s.environment;
        f.image = photo.filename().string();
        f.truth = s.competent;
        try {
          f.p_known = j.at("known").at("p").get<double>();
          f.competence = j.at("competence").at("p").get<double>();
          f.verdict = j.at("competence").at("verdict").get<std::string>();
          f.action = j.at("action").get<std::string>();
          if (j.contains("prompt") && j["prompt"].is_object()) {
            f.prompt_id = j["prompt"].at("id").get<int64_t>();
          }
        } catch (const json::exception& e) {
          return DataLossError("unexpected /v1/assess answer: " + std::string(e.what()));
        }
        f.asked = f.action == "ask_human";
        f.wrong = !f.asked && f.verdict != (s.competent ? "competent" : "incompetent");
        PrintRow(f, o.table);
        if (f.asked && f.prompt_id != 0) {
          Status handled = HandlePrompt(f.prompt_id, s.competent, o, robot, expert);
          if (!handled.ok()) return handled;
        }
        frames.push_back(std::move(f));
      }
    }
  }
  return frames;
}

std::vector<DemoSummaryRow> Summarize(const std::vector<DemoFrame>& frames) {
  std::vector<DemoSummaryRow> rows;
  for (const DemoFrame& f : frames) {
    auto it = std::find_if(rows.begin(), rows.end(), [&](const DemoSummaryRow& r) {
      return r.pass == f.pass && r.environment == f.environment;
    });
    if (it == rows.end()) {
      rows.push_back({f.pass, f.environment, 0, 0, 0});
      it = rows.end() - 1;
    }
    ++it->frames;
    it->asks += f.asked ? 1 : 0;
    it->wrong += f.wrong ? 1 : 0;
  }
  return rows;
}

void PrintSummary(const std::vector<DemoSummaryRow>& rows, std::FILE* out) {
  std::fprintf(out, "\nsummary: asks and wrong verdicts (on frames it did not ask about)\n");
  std::fprintf(out, "pass  %-12s %6s %5s %6s\n", "environment", "frames", "asks", "wrong");
  for (const DemoSummaryRow& r : rows) {
    std::fprintf(out, "%4d  %-12s %6d %5d %6d\n", r.pass, r.environment.c_str(), r.frames, r.asks,
                 r.wrong);
  }
}

json SummaryJson(const std::vector<DemoSummaryRow>& rows, const std::vector<DemoFrame>& frames) {
  json passes = json::array();
  for (const DemoSummaryRow& r : rows) {
    if (passes.empty() || passes.back()["pass"] != r.pass) {
      passes.push_back({{"pass", r.pass},
                        {"frames", 0},
                        {"asks", 0},
                        {"wrong", 0},
                        {"environments", json::array()}});
    }
    json& p = passes.back();
    const bool first_asked = std::any_of(frames.begin(), frames.end(), [&](const DemoFrame& f) {
      return f.pass == r.pass && f.environment == r.environment && f.asked &&
             std::none_of(frames.begin(), frames.end(), [&](const DemoFrame& g) {
               return g.pass == f.pass && g.environment == f.environment && g.frame < f.frame;
             });
    });
    p["frames"] = p["frames"].get<int>() + r.frames;
    p["asks"] = p["asks"].get<int>() + r.asks;
    p["wrong"] = p["wrong"].get<int>() + r.wrong;
    p["environments"].push_back({{"environment", r.environment},
                                 {"frames", r.frames},
                                 {"asks", r.asks},
                                 {"wrong", r.wrong},
                                 {"first_frame_asked", first_asked}});
  }
  json list = json::array();
  for (const DemoFrame& f : frames) {
    list.push_back({{"pass", f.pass},
                    {"frame", f.frame},
                    {"environment", f.environment},
                    {"image", f.image},
                    {"truth", f.truth},
                    {"p_known", f.p_known},
                    {"competence", f.competence},
                    {"verdict", f.verdict},
                    {"action", f.action},
                    {"asked", f.asked},
                    {"prompt_id", f.prompt_id},
                    {"wrong", f.wrong}});
  }
  return {{"passes", passes}, {"frames", list}};
}

}  // namespace kenning::cli
