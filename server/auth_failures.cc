#include "server/auth_failures.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "ontology/clock.h"
#include "ontology/json_mapping.h"

namespace kenning::server {

AuthFailures::Window* AuthFailures::Find(const std::string& client, int64_t now_ms, bool create) {
  auto it = windows_.find(client);
  if (it != windows_.end()) return &it->second;
  if (windows_.size() < options_.max_addresses) {
    if (!create) return nullptr;
    order_.emplace_back(now_ms, client);
    Window& w = windows_[client];
    w.start_ms = now_ms;
    return &w;
  }
  if (!overflow_ && create) {
    overflow_ = Window{};
    overflow_->start_ms = now_ms;
  }
  return overflow_ ? &*overflow_ : nullptr;
}

int64_t AuthFailures::LimitedFor(const std::string& client, int64_t now_ms) {
  const Window* w = Find(client, now_ms, false);
  if (w == nullptr || w->guesses < options_.max_failures) return 0;
  return std::max<int64_t>(1, w->start_ms + options_.window_ms - now_ms);
}

void AuthFailures::Record(const std::string& client, const std::string& route, Reason reason,
                          int64_t now_ms) {
  Window& w = *Find(client, now_ms, true);
  ++w.count;
  if (reason != Reason::kMissing) ++w.guesses;
  ++w.reasons[static_cast<size_t>(reason)];
  ++w.routes[route];
  w.last_ms = now_ms;
}

std::vector<ontology::AuditEntry> AuthFailures::Expire(int64_t now_ms) {
  std::vector<ontology::AuditEntry> rows;
  while (!order_.empty() && now_ms - order_.front().first >= options_.window_ms) {
    auto it = windows_.find(order_.front().second);
    rows.push_back(Row(it->first, it->second));
    windows_.erase(it);
    order_.pop_front();
  }
  if (overflow_ && now_ms - overflow_->start_ms >= options_.window_ms) {
    rows.push_back(Row(kOverflowActor, *overflow_));
    overflow_.reset();
  }
  return rows;
}

std::vector<ontology::AuditEntry> AuthFailures::Drain() {
  std::vector<ontology::AuditEntry> rows;
  for (const auto& [start, client] : order_) rows.push_back(Row(client, windows_.at(client)));
  if (overflow_) rows.push_back(Row(kOverflowActor, *overflow_));
  windows_.clear();
  order_.clear();
  overflow_.reset();
  return rows;
}

ontology::AuditEntry AuthFailures::Row(const std::string& client, const Window& w) const {
  const int64_t limited = w.reasons[static_cast<size_t>(Reason::kLimited)];
  nlohmann::json details = {{"count", w.count},
                            {"first", ontology::FormatUtcMillis(w.start_ms)},
                            {"last", ontology::FormatUtcMillis(w.last_ms)},
                            {"window_s", options_.window_ms / 1000},
                            {"routes", w.routes},
                            {"reasons",
                             {{"missing", w.reasons[static_cast<size_t>(Reason::kMissing)]},
                              {"malformed", w.reasons[static_cast<size_t>(Reason::kMalformed)]},
                              {"rejected", w.reasons[static_cast<size_t>(Reason::kRejected)]},
                              {"limited", limited}}}};
  if (client == kOverflowActor) {
    details["overflow"] =
        "more than " + std::to_string(options_.max_addresses) +
        " addresses failed within one window; the failures of the others are counted here";
  }
  ontology::AuditEntry entry;
  entry.actor = client;
  entry.role = "anonymous";
  entry.action = "auth.fail";
  entry.entity = "address";
  entry.entity_id = client;
  entry.outcome = limited > 0 ? "resource_exhausted" : "unauthenticated";
  entry.details_json = ontology::DumpJson(details);
  return entry;
}

}  // namespace kenning::server
