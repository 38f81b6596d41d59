#include "server/audit_batcher.h"

#include <cstdio>

namespace kenning::server {

AuditBatcher::AuditBatcher(ontology::Store& store, std::chrono::milliseconds interval,
                           size_t max_rows)
    : store_(store), interval_(interval), max_rows_(max_rows), thread_([this] { Loop(); }) {}

AuditBatcher::~AuditBatcher() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
  (void)Flush();
}

void AuditBatcher::Add(ontology::AuditEntry entry) {
  bool full;
  {
    std::lock_guard<std::mutex> lock(mu_);
    pending_.push_back(std::move(entry));
    full = pending_.size() >= max_rows_;
  }
  if (full) cv_.notify_all();
}

Status AuditBatcher::Flush() {
  std::lock_guard<std::mutex> write_lock(write_mu_);  // rows stay in order
  std::vector<ontology::AuditEntry> rows;
  {
    std::lock_guard<std::mutex> lock(mu_);
    rows.swap(pending_);
  }
  if (rows.empty()) return Status::Ok();
  auto appended = store_.AppendAudits(rows);
  std::lock_guard<std::mutex> lock(mu_);
  if (!appended.ok()) {
    failed_ += rows.size();
    std::fprintf(stderr, "kenning: %zu assessment audit rows not written: %s\n", rows.size(),
                 appended.status().ToString().c_str());
    return appended.status();
  }
  written_ += rows.size();
  return Status::Ok();
}

void AuditBatcher::Loop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    cv_.wait_for(lock, interval_, [&] { return stop_ || pending_.size() >= max_rows_; });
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

uint64_t AuditBatcher::failed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return failed_;
}

}  // namespace kenning::server
