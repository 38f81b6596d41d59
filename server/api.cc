#include "server/api.h"

#include <chrono>
#include <cstdio>
#include <exception>

#include "base/cores.h"
#include "ontology/clock.h"
#include "server/assessment_json.h"
#include "server/http_server.h"
#include "server/json_body.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

std::vector<std::string> Segments(const std::string& path) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '/') {
      ++i;
      continue;
    }
    size_t j = path.find('/', i);
    if (j == std::string::npos) j = path.size();
    out.push_back(path.substr(i, j - i));
    i = j;
  }
  return out;
}

bool Match(const std::vector<std::string>& pattern, const std::vector<std::string>& path,
           std::map<std::string, std::string>* params) {
  if (pattern.size() != path.size()) return false;
  for (size_t i = 0; i < pattern.size(); ++i) {
    const std::string& p = pattern[i];
    if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
      if (path[i].empty()) return false;
      (*params)[p.substr(1, p.size() - 2)] = path[i];
    } else if (p != path[i]) {
      return false;
    }
  }
  return true;
}

void SecurityHeaders(HttpResponse& r, bool api) {
  r.headers["Content-Security-Policy"] =
      "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
      "connect-src 'self'; font-src 'self'; base-uri 'none'; form-action 'self'; "
      "frame-ancestors 'none'";
  r.headers["X-Content-Type-Options"] = "nosniff";
  r.headers["Referrer-Policy"] = "no-referrer";
  r.headers["X-Frame-Options"] = "DENY";
  r.headers["Cache-Control"] = api ? "no-store" : "no-cache";
}

}  // namespace

unsigned RoleBit(ontology::Role role) {
  switch (role) {
    case ontology::Role::kRobot: return kRobot;
    case ontology::Role::kExpert: return kExpert;
    case ontology::Role::kAuditor: return kAuditor;
    case ontology::Role::kAdmin: return kAdmin;
  }
  return 0;
}

int64_t RequestContext::Id(const std::string& name, const std::string& what) const {
  auto it = params.find(name);
  const std::string text = it == params.end() ? "" : it->second;
  int64_t v = 0;
  bool ok = !text.empty() && text.size() <= 18;
  for (char c : text) ok = ok && c >= '0' && c <= '9';
  if (ok) v = std::stoll(text);
  if (!ok || v <= 0) throw Problem(404, "not-found", "no " + what + " '" + text + "'", name);
  return v;
}

void ApiState::RememberPrompt(int64_t id, nlohmann::json assessment) {
  std::lock_guard<std::mutex> lock(prompts_mu_);
  prompt_assessments_[id] = std::move(assessment);
  while (prompt_assessments_.size() > 10000) prompt_assessments_.erase(prompt_assessments_.begin());
}

nlohmann::json ApiState::PromptAssessment(int64_t id) const {
  std::lock_guard<std::mutex> lock(prompts_mu_);
  auto it = prompt_assessments_.find(id);
  return it == prompt_assessments_.end() ? nlohmann::json(nullptr) : it->second;
}

nlohmann::json ApiState::PromptView(const ontology::FeedbackPrompt& p) const {
  return PromptJson(p, PromptAssessment(p.id), deps.service->Deadline(p),
                    ontology::NowUnixMillis());
}

void ApiState::ForgetPrompt(int64_t id) {
  std::lock_guard<std::mutex> lock(prompts_mu_);
  prompt_assessments_.erase(id);
}

std::shared_ptr<WaitBudget::Lease> ApiState::LeaseWait(const RequestContext& ctx) {
  auto lease = waits->Acquire(ctx.actor.role + ":" + ctx.actor.name);
  if (lease.ok()) return *std::move(lease);
  const bool mine = lease.status().code() == StatusCode::kResourceExhausted;
  Problem p(mine ? 429 : 503, mine ? "too-many-requests" : "unavailable", lease.status().message());
  p.headers["Retry-After"] = mine ? "5" : "2";
  throw p;
}

Api::Api(ApiDeps deps) : state_(std::make_unique<ApiState>()) {
  state_->deps = std::move(deps);
  const ApiLimits& limits = state_->deps.limits;
  state_->waits = std::make_unique<WaitBudget>(
      limits.max_waits_per_token,
      limits.max_waits > 0 ? limits.max_waits : DefaultMaxWaits(HttpLimits{}.threads));
  WaitBudget* waits = state_->waits.get();
  state_->metrics.AddGauge("kenning_waits_active",
                           "Prompt long-polls and event streams held now (each holds a thread).",
                           [waits] { return static_cast<double>(waits->active()); });
  state_->metrics.AddGauge("kenning_waits_limit",
                           "Long-polls and event streams that may be held at once.",
                           [waits] { return static_cast<double>(waits->total()); });
  state_->audit = std::make_unique<AuditBatcher>(*state_->deps.store);
  state_->auth = std::make_unique<Authenticator>(
      *state_->deps.store, limits.auth,
      [audit = state_->audit.get()](ontology::AuditEntry row) { audit->Add(std::move(row)); });
  const int slots = state_->deps.limits.assess_slots;
  if (slots != 0) {
    state_->assess_gate = std::make_unique<FifoGate>(slots > 0 ? static_cast<size_t>(slots)
                                                               : static_cast<size_t>(Cores()) + 1);
  }
  state_->started_at = ontology::FormatUtcMillis(ontology::NowUnixMillis());
  for (auto group : {AssessRoutes, PromptRoutes, KnowledgeRoutes, SkillRoutes, AuditRoutes,
                     AdminRoutes, RobotRoutes, SystemRoutes}) {
    for (Route& r : group(*state_)) routes_.push_back(std::move(r));
  }
  for (const Route& r : routes_) route_segments_.push_back(Segments(r.pattern));
}

Api::~Api() { Shutdown(); }

void Api::Shutdown() {
  state_->events.Close();
  state_->prompt_watch.Close();
  state_->auth->FlushFailures();
  (void)state_->audit->Flush();
}

HttpResponse Api::Handle(const HttpRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  std::string route = "unmatched";
  HttpResponse response;
  try {
    response = Dispatch(request, &route);
  } catch (const Problem& p) {
    response = ProblemResponse(p);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenning: %s %s failed: %s\n", request.method.c_str(),
                 request.path.c_str(), e.what());
    response = ProblemResponse(Problem(500, "internal",
                                       "an unexpected error ended the request; it is logged. "
                                       "Retry, and report it if it persists."));
  }
  if (response.status == 401) response.headers["WWW-Authenticate"] = "Bearer realm=\"kenning\"";
  SecurityHeaders(response, request.path.rfind("/v1/", 0) == 0 || route != "static");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state_->metrics.Record(request.method, route, response.status, seconds);
  return response;
}

HttpResponse Api::Dispatch(const HttpRequest& request, std::string* route_name) {
  // One spelling per resource: "/v1/events/" or "//v1/events" would match
  // the route "/v1/events" once split, and so miss a front's per-location
  // limits (docs/deploy/nginx.conf).
  if (request.path != "/" && (request.path.empty() || request.path.back() == '/' ||
                              request.path.find("//") != std::string::npos)) {
    std::string canonical = "/";
    for (const std::string& s : Segments(request.path))
      canonical += (canonical.size() > 1 ? "/" : "") + s;
    throw Problem(404, "not-found",
                  "no route " + request.method + " " + request.path +
                      "; paths have no empty segments or trailing slash (did you mean " +
                      canonical + "?)");
  }
  const std::vector<std::string> path = Segments(request.path);
  const Route* found = nullptr;
  std::map<std::string, std::string> params;
  std::vector<std::string> allowed;
  for (size_t i = 0; i < routes_.size(); ++i) {
    const Route& r = routes_[i];
    std::map<std::string, std::string> p;
    if (!Match(route_segments_[i], path, &p)) continue;
    if (r.method == request.method) {
      found = &r;
      params = std::move(p);
      break;
    }
    allowed.push_back(r.method);
  }
  if (!found) {
    if (!allowed.empty()) {
      std::string list;
      for (const std::string& m : allowed) list += (list.empty() ? "" : ", ") + m;
      Problem p(405, "method-not-allowed",
                request.method + " is not allowed on " + request.path + "; use " + list);
      HttpResponse r = ProblemResponse(p);
      r.headers["Allow"] = list;
      *route_name = "method-not-allowed";
      return r;
    }
    throw Problem(404, "not-found",
                  "no route " + request.method + " " + request.path +
                      "; the API is described at /v1/openapi.yaml");
  }
  *route_name = found->pattern;
  RequestContext ctx{request, std::move(params), {}, 0};
  if (!(found->roles & kPublic)) {
    // The Authenticator counts failures per address and window; each window
    // is one audit row (server/auth_failures.h), not one row per failure.
    int64_t retry_after_s = 0;
    auto token = state_->auth->Authenticate(request.Header("Authorization"), request.remote_addr,
                                            request.method + " " + found->pattern, &retry_after_s);
    if (!token.ok()) {
      if (token.status().code() == StatusCode::kResourceExhausted) {
        HttpResponse r =
            ProblemResponse(Problem(429, "too-many-requests", token.status().message()));
        r.headers["Retry-After"] = std::to_string(retry_after_s);
        return r;
      }
      throw ProblemFromStatus(token.status());
    }
    ctx.actor = {token->name, std::string(ontology::RoleName(token->role))};
    ctx.role = RoleBit(token->role);
    if (!(ctx.role & (found->roles | kAdmin))) {
      throw Problem(403, "forbidden",
                    "the role '" + ctx.actor.role + "' may not " + request.method + " " +
                        found->pattern + "; ask an admin for a token with the right role");
    }
  }
  return found->handler(ctx);
}

}  // namespace kenning::server
