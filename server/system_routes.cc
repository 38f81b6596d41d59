// Health, identity, service information, metrics, the OpenAPI document and
// the page's static files.
#include <algorithm>
#include <filesystem>

#include "base/paths.h"
#include "search/calibration.h"
#include "server/api.h"
#include "server/fleet_sync.h"
#include "server/json_body.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const char* ContentType(const std::string& ext) {
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".json") return "application/json";
  return nullptr;
}

// Files below web_dir only: one or two plain path segments, known types.
HttpResponse StaticFile(const ApiState& state, const std::string& relative) {
  const std::string& root = state.deps.web_dir;
  if (root.empty()) throw Problem(404, "not-found", "this server has no web page (--web)");
  if (relative.find("..") != std::string::npos || relative.find('\\') != std::string::npos ||
      relative.empty() || relative.front() == '.') {
    throw Problem(404, "not-found", "no file " + relative);
  }
  const fs::path path = fs::path(root) / relative;
  const char* type = ContentType(path.extension().string());
  std::error_code ec;
  if (!type || !fs::is_regular_file(path, ec))
    throw Problem(404, "not-found", "no file " + relative);
  return HttpResponse::Text(200, type, ReadFileBytes(path));
}

// The histogram of nearest-other-reference distances, with S* (info's
// calibration report; the page marks S* on it).
json CalibrationHistogram(const reasoning::VisualSpace& visual) {
  json j = {{"edges", json::array()}, {"counts", json::array()}};
  auto distances = search::NearestOtherDistances(visual.images(), 1);
  if (!distances.ok() || distances->empty()) return j;
  const search::Histogram h = search::MakeHistogram(*distances, 30);
  const size_t bins = h.counts.size();
  for (size_t i = 0; i <= bins; ++i) j["edges"].push_back(h.lo + (h.hi - h.lo) * i / bins);
  j["counts"] = h.counts;
  return j;
}

json Info(ApiState& state) {
  auto snap = state.deps.service->snapshot();
  const reasoning::VisualSpace& visual = *snap->visual;
  int64_t memory = 0;
  for (const auto& [name, skill] : snap->skills)
    memory += static_cast<int64_t>(skill.memory->size());
  auto statements = state.deps.store->ListStatements({});
  auto prompts_open = state.deps.store->CountPrompts(ontology::PromptStatus::kPending);
  static std::mutex mu;
  static std::map<const reasoning::VisualSpace*, json> histograms;  // one per calibrated space
  json histogram;
  {
    std::lock_guard<std::mutex> lock(mu);
    auto it = histograms.find(&visual);
    if (it == histograms.end())
      it = histograms.emplace(&visual, CalibrationHistogram(visual)).first;
    histogram = it->second;
  }
  const auto& v = snap->versions;
  return {{"version", KENNING_VERSION},
          {"method", snap->method.name},
          {"versions",
           {{"method", v.method},
            {"vectors", v.vectors},
            {"embedder", v.embedder},
            {"references", v.references},
            {"calibration", v.calibration},
            {"knowledge", v.knowledge}}},
          {"embedder", state.deps.embedder_name},
          {"vectors", state.deps.vectors_info},
          {"references",
           {{"name", v.references},
            {"environments", visual.names()},
            {"images", visual.images().rows()}}},
          {"calibration",
           {{"s_star", visual.kernel_width()},
            {"scale", visual.scale()},
            {"kernel_width", visual.kernel_width()},
            {"report", v.calibration},
            {"histogram", histogram}}},
          {"counts",
           {{"memory", memory},
            {"statements", statements.ok() ? json(statements->size()) : json(nullptr)},
            {"prompts_open", prompts_open.ok() ? json(*prompts_open) : json(nullptr)},
            {"robots", state.robots.Robots().size()}}},
          {"skipped_statements", snap->skipped_statements},
          {"started_at", state.started_at}};
}

// How well concurrent frames share passes over the reference images (read
// from the current snapshot at scrape time) and the sessions kept.
void AddServiceMetrics(ApiState& state) {
  auto counts = [&state]() -> search::BatchedScan::Counts {
    auto snap = state.deps.service ? state.deps.service->snapshot() : nullptr;
    return snap && snap->visual ? snap->visual->scan_counts() : search::BatchedScan::Counts{};
  };
  state.metrics.AddCounter("kenning_reference_scan_passes_total",
                           "Passes over the reference images.",
                           [counts] { return static_cast<double>(counts().passes); });
  state.metrics.AddCounter("kenning_reference_scans_total",
                           "Frames scanned against the reference images (passes are shared).",
                           [counts] { return static_cast<double>(counts().scans); });
  state.metrics.AddCounter(
      "kenning_observations_not_written_total",
      "Queued observations of frames that joined a prompt the store did not write (logged).",
      [&state] {
        return state.deps.service
                   ? static_cast<double>(state.deps.service->observations_not_written())
                   : 0.0;
      });
  state.metrics.AddGauge(
      "kenning_sessions", "Robot sessions whose state is kept (last endpoint, last action).",
      [&state] {
        return state.deps.service ? static_cast<double>(state.deps.service->session_count()) : 0.0;
      });
  auto index = [&state] {
    return state.deps.service ? state.deps.service->index_counts()
                              : reasoning::CompetenceService::IndexCounts{};
  };
  state.metrics.AddCounter("kenning_memory_index_builds_total",
                           "HNSW graph builds of large memories published (background thread).",
                           [index] { return static_cast<double>(index().built); });
  state.metrics.AddCounter("kenning_memory_index_failures_total",
                           "HNSW graph builds that failed; the memory keeps an exact tail.",
                           [index] { return static_cast<double>(index().failed); });
  state.metrics.AddGaugeFamily(
      "kenning_memory_rows", "Experiences in a skill's memory (the snapshot in force).", "skill",
      [&state] {
        Metrics::Samples rows;
        auto snap = state.deps.service ? state.deps.service->snapshot() : nullptr;
        if (!snap) return rows;
        for (const auto& [skill, model] : snap->skills) {
          rows.emplace_back(skill, static_cast<double>(model.memory->size()));
        }
        return rows;
      });
}

}  // namespace

std::vector<Route> SystemRoutes(ApiState& state) {
  AddServiceMetrics(state);
  return {
      {"GET", "/healthz", kPublic,
       [](RequestContext&) {
         return JsonResponse({{"status", "ok"}});
       }},
      {"GET", "/readyz", kPublic,
       [&state](RequestContext&) {
         if (!state.deps.service || !state.deps.service->snapshot() || state.events.closed()) {
           throw Problem(503, "unavailable", "the model is not loaded or the server is stopping");
         }
         if (state.fleet != nullptr && !state.fleet->caught_up()) {
           throw Problem(503, "unavailable",
                         "catching up with the changes other replicas made to the store");
         }
         return JsonResponse({{"status", "ready"}});
       }},
      {"GET", "/metrics", kAuditor,
       [&state](RequestContext&) {
         return HttpResponse::Text(200, "text/plain; version=0.0.4",
                                   state.metrics.Render() + state.audit->RenderMetrics());
       }},
      {"GET", "/v1/openapi.yaml", kPublic,
       [&state](RequestContext&) {
         std::string text = ReadFileBytes(state.deps.openapi_path);
         if (text.empty()) throw Problem(404, "not-found", "the OpenAPI document is not installed");
         return HttpResponse::Text(200, "application/yaml", text);
       }},
      {"GET", "/v1/whoami", kAnyRole,
       [](RequestContext& ctx) {
         return JsonResponse({{"name", ctx.actor.name}, {"role", ctx.actor.role}});
       }},
      {"GET", "/v1/info", kAnyRole,
       [&state](RequestContext&) { return JsonResponse(Info(state)); }},
      {"GET", "/", kPublic, [&state](RequestContext&) { return StaticFile(state, "index.html"); }},
      {"GET", "/{file}", kPublic,
       [&state](RequestContext& ctx) { return StaticFile(state, ctx.params["file"]); }},
      {"GET", "/vendor/{file}", kPublic,
       [&state](RequestContext& ctx) { return StaticFile(state, "vendor/" + ctx.params["file"]); }},
  };
}

}  // namespace kenning::server
