#include "server/audit_batcher.h"

#include <cstdio>
#include <iterator>
#include <sstream>

namespace kenning::server {

AuditBatcher::AuditBatcher(ontology::Store& store, std::chrono::milliseconds interval,
                           size_t max_rows, size_t max_pending)
    : store_(store),
      interval_(interval),
      max_rows_(max_rows),
      max_pending_(max_pending),
      thread_([this] { Loop(); }) {}

AuditBatcher::~AuditBatcher() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
  Status last = Flush();
  if (!last.ok()) {
    std::fprintf(stderr, "kenning: %zu assessment audit rows lost at shutdown: %s\n", pending(),
                 last.ToString().c_str());
  }
}

void AuditBatcher::Add(ontology::AuditEntry entry) {
  bool full;
  {
    std::lock_guard<std::mutex> lock(mu_);
    pending_.push_back(std::move(entry));
    DropOverflow();
    full = pending_.size() >= max_rows_;
  }
  if (full) cv_.notify_all();
}

void AuditBatcher::DropOverflow() {
  if (pending_.size() <= max_pending_) return;
  if (!dropping_) {
    std::fprintf(stderr,
                 "kenning: %zu assessment audit rows are waiting for the store; dropping the "
                 "oldest (counted in kenning_audit_rows_dropped_total) until it accepts writes\n",
                 pending_.size());
    dropping_ = true;
  }
  while (pending_.size() > max_pending_) {
    pending_.pop_front();
    ++dropped_;
  }
}

Status AuditBatcher::Flush() {
  std::lock_guard<std::mutex> write_lock(write_mu_);  // rows stay in order
  std::vector<ontology::AuditEntry> rows;
  {
    std::lock_guard<std::mutex> lock(mu_);
    rows.assign(std::make_move_iterator(pending_.begin()), std::make_move_iterator(pending_.end()));
    pending_.clear();
  }
  if (rows.empty()) return Status::Ok();
  // One transaction: it either wrote every row or none of them.
  auto appended = store_.AppendAudits(rows);
  std::lock_guard<std::mutex> lock(mu_);
  if (!appended.ok()) {
    ++failed_flushes_;
    if (failures_in_row_++ == 0) {
      std::fprintf(stderr,
                   "kenning: %zu assessment audit rows not written, kept and retried every %lld "
                   "ms: %s\n",
                   rows.size(), static_cast<long long>(interval_.count()),
                   appended.status().ToString().c_str());
    }
    pending_.insert(pending_.begin(), std::make_move_iterator(rows.begin()),
                    std::make_move_iterator(rows.end()));
    DropOverflow();
    return appended.status();
  }
  if (failures_in_row_ > 0) {
    std::fprintf(stderr, "kenning: assessment audit rows written again after %llu failed tries\n",
                 static_cast<unsigned long long>(failures_in_row_));
  }
  failures_in_row_ = 0;
  dropping_ = false;
  written_ += rows.size();
  return Status::Ok();
}

void AuditBatcher::Loop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    // After a failure, wait a full interval: a full queue must not retry in a
    // busy loop against a full disk.
    const bool failing = failures_in_row_ > 0;
    cv_.wait_for(lock, interval_,
                 [&] { return stop_ || (!failing && pending_.size() >= max_rows_); });
    if (pending_.empty()) continue;
    lock.unlock();
    (void)Flush();
    lock.lock();
  }
}

uint64_t AuditBatcher::written() const {
  std::lock_guard<std::mutex> lock(mu_);
  return written_;
}

uint64_t AuditBatcher::failed_flushes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return failed_flushes_;
}

uint64_t AuditBatcher::dropped() const {
  std::lock_guard<std::mutex> lock(mu_);
  return dropped_;
}

size_t AuditBatcher::pending() const {
  std::lock_guard<std::mutex> lock(mu_);
  return pending_.size();
}

std::string AuditBatcher::RenderMetrics() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::ostringstream out;
  auto metric = [&](const char* name, const char* type, const char* help, uint64_t value) {
    out << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n"
        << name << " " << value << "\n";
  };
  metric("kenning_audit_rows_written_total", "counter", "Assessment audit rows written.", written_);
  metric("kenning_audit_flush_failures_total", "counter",
         "Audit group writes the store refused; their rows were kept and retried.",
         failed_flushes_);
  metric("kenning_audit_rows_dropped_total", "counter",
         "Assessment audit rows dropped because the queue passed its limit.", dropped_);
  metric("kenning_audit_rows_pending", "gauge", "Assessment audit rows waiting to be written.",
         pending_.size());
  return out.str();
}

}  // namespace kenning::server
