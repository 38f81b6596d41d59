#ifndef KENNING_SERVER_API_H_
#define KENNING_SERVER_API_H_

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/fifo_gate.h"
#include "ontology/store.h"
#include "reasoning/competence_service.h"
#include "server/audit_batcher.h"
#include "server/auth.h"
#include "server/event_bus.h"
#include "server/http.h"
#include "server/metrics.h"
#include "server/prompt_watch.h"
#include "server/robot_log.h"
#include "server/route.h"
#include "server/wait_budget.h"
#include "vision/visual_embedder.h"

namespace kenning::server {

class FleetSync;

//! Limits on what a request may carry; each is configuration.
struct ApiLimits {
  size_t max_image_bytes = 8u << 20;      //!< encoded image
  int64_t max_image_pixels = 40'000'000;  //!< decoded width × height
  size_t max_embedding_dim = 65536;       //!< numbers in an `embedding`
  size_t max_batch_frames = 256;          //!< frames in one /v1/assess/batch
  int max_wait_s = 60;                    //!< longest prompt long-poll
  //! Prompt long-polls and event streams one token may hold at once (429 past it).
  size_t max_waits_per_token = 4;
  //! Long-polls and event streams held at once by everybody (503 past it); 0:
  //! three quarters of the HTTP connection threads, set by the host.
  size_t max_waits = 0;
  //! Frames assessed at once; the others queue in arrival order (FifoGate).
  //! 0: no limit; -1: the cores + 1.
  int assess_slots = -1;
  //! The limit on failed authentications and their audit rows.
  AuthOptions auth;
};

//! The waits (long-polls and event streams) allowed at once when
//! ApiLimits::max_waits is 0: three quarters of the connection threads, so
//! the rest always serve assessments and health checks.
inline size_t DefaultMaxWaits(size_t http_threads) {
  return http_threads * 3 / 4 > 0 ? http_threads * 3 / 4 : 1;
}

//! What the handlers work with. Everything here outlives the Api.
struct ApiDeps {
  ontology::Store* store = nullptr;
  reasoning::CompetenceService* service = nullptr;
  vision::VisualEmbedder* embedder = nullptr;  //!< null: image input answers 503
  std::string embedder_name;
  std::string vectors_info;  //!< the word-vector file's provenance
  std::string web_dir;       //!< static files for "/", empty: none
  std::string openapi_path;  //!< docs/openapi.yaml, served at /v1/openapi.yaml
  ApiLimits limits;
};

//! The shared state of one running API: dependencies plus the server-owned
//! parts (events, metrics, authentication, the audit batcher, robot logs).
struct ApiState {
  ApiDeps deps;
  EventBus events;
  PromptWatch prompt_watch;           //!< wakes a prompt's long-polls when it is answered
  std::unique_ptr<WaitBudget> waits;  //!< long-polls and event streams held at once
  Metrics metrics;
  std::unique_ptr<Authenticator> auth;
  std::unique_ptr<AuditBatcher> audit;
  RobotLog robots;
  std::string started_at;
  std::unique_ptr<FifoGate> assess_gate;  //!< null: no limit (ApiLimits::assess_slots 0)
  //! Follows the other writers of the store; null when nothing does
  //! (in-process tests). Not ready until it has caught up.
  FleetSync* fleet = nullptr;

  //! The assessment that raised each open prompt (for the inbox), bounded.
  void RememberPrompt(int64_t id, nlohmann::json assessment);
  nlohmann::json PromptAssessment(int64_t id) const;
  void ForgetPrompt(int64_t id);
  //! The prompt as the API shows it: PromptJson with the assessment that
  //! raised it and its deadline under the settings in force now.
  nlohmann::json PromptView(const ontology::FeedbackPrompt& p) const;
  //! A lease for one long-poll or event stream of the caller, or throws the
  //! 429 (this token holds its most) or 503 (the server holds its most)
  //! Problem, both with Retry-After.
  std::shared_ptr<WaitBudget::Lease> LeaseWait(const RequestContext& ctx);

 private:
  mutable std::mutex prompts_mu_;
  std::map<int64_t, nlohmann::json> prompt_assessments_;
};

//! Route groups, one per resource family (server/*_routes.cc).
std::vector<Route> AssessRoutes(ApiState& state);
std::vector<Route> PromptRoutes(ApiState& state);
std::vector<Route> KnowledgeRoutes(ApiState& state);
std::vector<Route> SkillRoutes(ApiState& state);
std::vector<Route> AuditRoutes(ApiState& state);
std::vector<Route> AdminRoutes(ApiState& state);
std::vector<Route> RobotRoutes(ApiState& state);
std::vector<Route> SystemRoutes(ApiState& state);

//! kenning's REST API: the route table, and the one place that
//! authenticates, checks roles, maps errors to problem+json, adds the
//! security headers and records metrics. Thread-safe.
class Api {
 public:
  explicit Api(ApiDeps deps);
  ~Api();

  HttpResponse Handle(const HttpRequest& request);
  //! The route table (method, pattern, roles), for the OpenAPI contract.
  const std::vector<Route>& routes() const { return routes_; }
  ApiState& state() { return *state_; }
  //! Wakes long-polls and event streams and flushes pending audit rows.
  void Shutdown();

 private:
  HttpResponse Dispatch(const HttpRequest& request, std::string* route_name);
  std::unique_ptr<ApiState> state_;
  std::vector<Route> routes_;
  std::vector<std::vector<std::string>> route_segments_;  // routes_[i].pattern split once
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_API_H_
