#include "server/fleet_sync.h"

#include <charconv>
#include <cstdio>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

namespace kenning::server {
namespace {

using nlohmann::json;

constexpr size_t kPage = 256;  // audit rows read at a time

std::optional<int64_t> ParseId(const std::string& text) {
  int64_t id = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return id;
}

// One event as it travels between replicas: its data is already JSON.
std::string EventMessageItem(const Event& e) {
  return "{\"type\":" + json(e.type).dump() + ",\"robot\":" + json(e.robot).dump() +
         ",\"data\":" + e.data_json + "}";
}

}  // namespace

FleetSync::FleetSync(ApiState& state, std::unique_ptr<ontology::ChangeSignal> signal,
                     int64_t from_seq, FleetSyncOptions options)
    : state_(state),
      signal_(std::move(signal)),
      options_(options),
      cursor_(from_seq),
      counts_(std::make_shared<Counts>()) {
  struct Row {
    const char* name;
    const char* help;
    std::atomic<int64_t> Counts::*count;
  };
  for (const Row& row : {
           Row{"kenning_fleet_changes_applied_total",
               "Changes other writers of the store made that this replica applied",
               &Counts::changes},
           Row{"kenning_fleet_apply_failures_total",
               "Attempts to apply other writers' changes that failed (retried)", &Counts::failures},
           Row{"kenning_fleet_events_sent_total", "Events this replica sent to the other replicas",
               &Counts::sent},
           Row{"kenning_fleet_events_received_total",
               "Events of other replicas published on this replica's stream", &Counts::received},
           Row{"kenning_fleet_events_dropped_total", "Events too large to send to other replicas",
               &Counts::dropped},
       }) {
    state_.metrics.AddCounter(row.name, row.help, [counts = counts_, count = row.count] {
      return static_cast<double>(((*counts).*count).load());
    });
  }
  follow_ = std::thread([this] { Follow(); });
  if (signal_) forward_ = std::thread([this] { Forward(); });
}

FleetSync::~FleetSync() { Stop(); }

void FleetSync::Stop() {
  {
    std::lock_guard<std::mutex> lock(poll_mu_);
    stop_ = true;
  }
  poll_cv_.notify_all();
  if (follow_.joinable()) follow_.join();
  if (forward_.joinable()) forward_.join();
}

void FleetSync::Follow() {
  bool read = true;  // the changes since from_seq first
  while (!stop_) {
    if (read) {
      read = !CatchUp();  // a failure is retried after the next wait
      if (!read) caught_up_ = true;
    }
    if (reload_.exchange(false) && !state_.deps.service->ReloadKnowledge().ok()) {
      reload_ = true;  // after the next wait
    }
    if (stop_) return;
    if (signal_) {
      std::vector<std::string> messages;
      if (signal_->Wait(options_.poll, &messages)) read = true;
      Receive(messages);
    } else {
      std::unique_lock<std::mutex> lock(poll_mu_);
      poll_cv_.wait_for(lock, options_.poll, [this] { return stop_.load(); });
      read = true;
    }
  }
}

bool FleetSync::CatchUp() {
  while (!stop_) {
    auto page = state_.deps.store->ChangesAfter(cursor_, kPage);
    if (!page.ok()) {
      ++counts_->failures;
      return false;
    }
    if (!page->changes.empty()) {
      Status applied = Apply(page->changes);
      if (!applied.ok()) {
        ++counts_->failures;
        if (!failing_) {  // said once a run of failures, not at every retry
          std::fprintf(stderr,
                       "kenning: applying other replicas' changes failed (retrying until it "
                       "works): %s\n",
                       applied.ToString().c_str());
        }
        failing_ = true;
        return false;
      }
      failing_ = false;
      counts_->changes += static_cast<int64_t>(page->changes.size());
    }
    cursor_ = page->last_seq;
    if (!page->more) return true;
  }
  return false;
}

Status FleetSync::Apply(const std::vector<ontology::StoreChange>& changes) {
  reasoning::RemoteChanges remote;
  bool tokens = false;
  for (const ontology::StoreChange& c : changes) {
    if (c.action.starts_with("prompt.")) {
      if (auto id = ParseId(c.entity_id)) {
        remote.prompts.push_back(*id);
        if (c.action == "prompt.retract") remote.retracted.push_back(*id);
      }
    } else if (c.action.starts_with("memory.")) {
      remote.memories = true;
    } else if (c.action.starts_with("token.")) {
      tokens = true;
    } else if (c.action.starts_with("statement.") || c.action.starts_with("concept.") ||
               c.action.starts_with("relation.") || c.action.starts_with("graph.") ||
               c.action.starts_with("knowledge.") || c.action.starts_with("skill.")) {
      remote.knowledge = true;
    }
  }
  if (tokens) state_.auth->Invalidate();
  KENNING_ASSIGN_OR_RETURN(std::vector<ontology::FeedbackPrompt> prompts,
                           state_.deps.service->ApplyRemote(remote));
  for (const ontology::FeedbackPrompt& p : prompts) {
    if (p.status == ontology::PromptStatus::kAnswered && p.answer) {
      state_.ForgetPrompt(p.id);
      state_.robots.AddAnswer(p.robot, p.id, *p.answer, p.answered_at);
    }
    state_.prompt_watch.Notify(p.id);
  }
  return Status::Ok();
}

void FleetSync::Receive(const std::vector<std::string>& messages) {
  for (const std::string& message : messages) {
    json items = json::parse(message, nullptr, false);
    if (!items.is_array()) continue;
    for (const json& item : items) {
      if (!item.is_object() || !item.contains("type") || !item["type"].is_string()) continue;
      const json& data = item.value("data", json::object());
      if (item["type"] == "prompt.raised" && data.contains("id") &&
          data["id"].is_number_integer() && data.contains("assessment")) {
        state_.RememberPrompt(data["id"].get<int64_t>(), data["assessment"]);
      }
      state_.events.Publish(item["type"].get<std::string>(), data.dump(),
                            item.value("robot", std::string()), /*remote=*/true);
      ++counts_->received;
    }
  }
}

void FleetSync::Forward() {
  uint64_t after = state_.events.last_seq();
  while (!stop_ && !state_.events.closed()) {
    std::vector<Event> events = state_.events.WaitAfter(after, options_.poll);
    if (events.empty()) continue;
    after = events.back().seq;
    std::string message;
    int64_t items = 0;
    auto send = [&] {
      if (message.empty()) return;
      message += "]";
      if (signal_->Broadcast(message).ok()) counts_->sent += items;
      message.clear();
      items = 0;
    };
    for (const Event& e : LatestAssessments(std::move(events))) {
      if (e.remote) continue;
      std::string item = EventMessageItem(e);
      if (item.size() + 2 > ontology::ChangeSignal::kMaxMessage) {
        ++counts_->dropped;
        continue;
      }
      if (message.size() + item.size() + 2 > ontology::ChangeSignal::kMaxMessage) send();
      message += message.empty() ? "[" : ",";
      message += item;
      ++items;
    }
    send();
    std::unique_lock<std::mutex> lock(poll_mu_);
    poll_cv_.wait_for(lock, options_.forward_tick, [this] { return stop_.load(); });
  }
}

}  // namespace kenning::server
