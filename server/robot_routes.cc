// Robots and their timelines, the embedding map, and the live event stream.
#include <cctype>
#include <chrono>
#include <map>
#include <mutex>
#include <thread>

#include "server/api.h"
#include "server/assessment_json.h"
#include "server/json_body.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

// The first two principal axes of `x` (rows are points) by power iteration
// with deflation: cheap for N × 1280 where a full eigen-decomposition of the
// 1280 × 1280 covariance is not.
struct Projection {
  search::Vector mean;
  search::Vector axis[2];
};

Projection Principal(const search::Matrix& x) {
  Projection p;
  p.mean = x.colwise().mean().transpose();
  const search::Matrix c = x.rowwise() - p.mean.transpose();
  for (int k = 0; k < 2; ++k) {
    search::Vector v = search::Vector::Ones(x.cols()).normalized();
    for (int it = 0; it < 60; ++it) {
      search::Vector w = c.transpose() * (c * v);
      if (k == 1) w -= p.axis[0] * p.axis[0].dot(w);
      const float n = w.norm();
      if (n == 0) break;
      v = w / n;
    }
    p.axis[k] = v;
  }
  return p;
}

json Map(ApiState& state) {
  auto snap = state.deps.service->snapshot();
  const reasoning::VisualSpace& visual = *snap->visual;
  static std::mutex mu;
  static std::map<const reasoning::VisualSpace*, Projection> cache;
  Projection proj;
  {
    std::lock_guard<std::mutex> lock(mu);
    auto it = cache.find(&visual);
    if (it == cache.end()) it = cache.emplace(&visual, Principal(visual.images())).first;
    proj = it->second;
  }
  auto project = [&](const search::Vector& g) {
    const search::Vector c = g - proj.mean;
    return std::pair<double, double>(proj.axis[0].dot(c), proj.axis[1].dot(c));
  };
  json refs = json::array();
  std::map<int, int> shown;
  const search::Matrix& images = visual.images();
  for (Eigen::Index i = 0; i < images.rows(); ++i) {
    const int env = visual.image_environment()[static_cast<size_t>(i)];
    if (shown[env]++ >= 40) continue;  // a readable sample per environment
    auto [x, y] = project(images.row(i).transpose());
    refs.push_back({{"environment", visual.names()[static_cast<size_t>(env)]}, {"x", x}, {"y", y}});
  }
  json frames = json::array();
  for (const RecentFrame& f : state.robots.Recent()) {
    if (f.embedding.size() != visual.dim()) continue;
    auto [x, y] = project(visual.Features(f.embedding));
    frames.push_back({{"robot", f.robot}, {"verdict", f.verdict}, {"x", x}, {"y", y}});
  }
  return {{"references", refs}, {"frames", frames}};
}

// A robot id as one URL path segment (RFC 3986 unreserved kept).
std::string PathSegment(const std::string& text) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      out += {'%', kHex[c >> 4], kHex[c & 15]};
    }
  }
  return out;
}

json RobotJson(const RobotSummary& r) {
  return {{"robot", r.robot},
          {"assessments", r.assessments},
          {"last_seen", r.last_seen},
          {"last", r.last ? ToJson(*r.last) : json(nullptr)},
          {"frame_url",
           r.has_frame ? json("/v1/robots/" + PathSegment(r.robot) + "/frame") : json(nullptr)}};
}

// How often an event stream wakes at most: the events of one interval go
// out together, and a departed client is noticed within a second.
constexpr auto kStreamTick = std::chrono::milliseconds(50);
constexpr auto kStreamIdleCheck = std::chrono::seconds(1);
constexpr int kKeepAliveTicks = 15;  // a comment after 15 idle checks

// GET /v1/events: server-sent events until the client leaves or the server
// stops. The stream holds a connection thread, so it holds a lease of the
// wait budget too.
HttpResponse Events(RequestContext& ctx, ApiState& state) {
  const std::string robot = ctx.http.Query("robot").value_or("");
  uint64_t after = state.events.last_seq();
  const std::string last_id = ctx.http.Header("Last-Event-ID");
  if (!last_id.empty() && last_id.find_first_not_of("0123456789") == std::string::npos &&
      last_id.size() < 19) {
    after = std::min<uint64_t>(after, std::stoull(last_id));
  }
  std::shared_ptr<WaitBudget::Lease> lease = state.LeaseWait(ctx);
  HttpResponse r;
  r.content_type = "text/event-stream";
  r.stream = [&state, robot, after, lease](StreamSink& sink) mutable {
    if (!sink.Write(": kenning events\n\n")) return;
    int idle = 0;
    while (!state.events.closed() && sink.Alive()) {
      std::vector<Event> events = state.events.WaitAfter(after, kStreamIdleCheck);
      if (events.empty()) {
        if (++idle >= kKeepAliveTicks) {
          idle = 0;
          if (state.events.closed() || !sink.Write(": keep-alive\n\n")) return;
        }
        continue;
      }
      idle = 0;
      after = events.back().seq;
      std::string text;
      for (const Event& e : LatestAssessments(std::move(events))) {
        if (!robot.empty() && e.robot != robot) continue;
        text += "id: " + std::to_string(e.seq) + "\nevent: " + e.type + "\ndata: " + e.data_json +
                "\n\n";
      }
      if (!text.empty() && !sink.Write(text)) return;
      std::this_thread::sleep_for(kStreamTick);
    }
  };
  return r;
}

}  // namespace

std::vector<Route> RobotRoutes(ApiState& state) {
  return {
      {"GET", "/v1/robots", kExpert | kAuditor,
       [&state](RequestContext&) {
         json out = json::array();
         for (const RobotSummary& r : state.robots.Robots()) out.push_back(RobotJson(r));
         return JsonResponse({{"robots", out}});
       }},
      {"GET", "/v1/robots/{id}/timeline", kExpert | kAuditor,
       [&state](RequestContext& ctx) {
         const std::string robot = ctx.params["id"];
         const int64_t after = QueryInt(ctx.http, "after", 0, 0, INT64_MAX);
         const int64_t limit = QueryInt(ctx.http, "limit", 1000, 1, 5000);
         auto points = state.robots.Timeline(robot, after, static_cast<size_t>(limit));
         if (!points) throw Problem(404, "not-found", "robot '" + robot + "' has not reported");
         json out = json::array();
         for (const TimelinePoint& p : *points) out.push_back(ToJson(p));
         return JsonResponse({{"robot", robot}, {"points", out}});
       }},
      {"GET", "/v1/robots/{id}/frame", kExpert | kAuditor,
       [&state](RequestContext& ctx) {
         std::string jpeg = state.robots.LatestFrame(ctx.params["id"]);
         if (jpeg.empty()) throw Problem(404, "not-found", "no frame image from this robot");
         return HttpResponse::Text(200, "image/jpeg", std::move(jpeg));
       }},
      {"GET", "/v1/map", kExpert | kAuditor,
       [&state](RequestContext&) { return JsonResponse(Map(state)); }},
      {"GET", "/v1/events", kExpert | kAuditor,
       [&state](RequestContext& ctx) { return Events(ctx, state); }},
  };
}

}  // namespace kenning::server
