#include "server/audit_batcher.h"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <sstream>

namespace kenning::server {

AuditBatcher::AuditBatcher(ontology::Store& store, std::chrono::milliseconds interval,
                           size_t max_rows, size_t max_pending, ontology::Clock clock)
    : store_(store),
      interval_(interval),
      max_rows_(max_rows),
      max_pending_(max_pending),
      clock_(std::move(clock)),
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
    std::fprintf(stderr, "kenning: %zu audit rows lost at shutdown: %s\n", pending(),
                 last.ToString().c_str());
  }
}

AuditBatcher::Ticket AuditBatcher::Add(ontology::AuditEntry entry) {
  if (entry.time.empty()) entry.time = ontology::FormatUtcMillis(clock_());
  bool full;
  Ticket ticket;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ticket = next_ticket_++;
    pending_.push_back({ticket, std::move(entry)});
    DropOverflow();
    full = pending_.size() >= max_rows_;
  }
  if (full) cv_.notify_all();
  return ticket;
}

void AuditBatcher::DropOverflow() {
  if (pending_.size() <= max_pending_) return;
  if (!dropping_) {
    std::fprintf(stderr,
                 "kenning: %zu audit rows are waiting for the store; dropping the oldest "
                 "(counted in kenning_audit_rows_dropped_total) until it accepts writes\n",
                 pending_.size());
    dropping_ = true;
  }
  const Ticket first = pending_.front().ticket;
  while (pending_.size() > max_pending_) {
    pending_.pop_front();
    ++dropped_;
  }
  const Ticket last = pending_.front().ticket - 1;
  if (!dropped_ranges_.empty() && dropped_ranges_.back().second + 1 == first) {
    dropped_ranges_.back().second = last;
  } else {
    dropped_ranges_.emplace_back(first, last);
    if (dropped_ranges_.size() > 1024) dropped_ranges_.pop_front();
  }
}

bool AuditBatcher::Settled(Ticket t) const {
  if (!pending_.empty() && t >= pending_.front().ticket) return false;
  return !(writing_last_ != 0 && t >= writing_first_ && t <= writing_last_);
}

bool AuditBatcher::Dropped(Ticket t) const {
  for (const auto& [first, last] : dropped_ranges_) {
    if (t >= first && t <= last) return true;
  }
  return false;
}

Status AuditBatcher::WaitWritten(const std::vector<Ticket>& tickets) {
  std::unique_lock<std::mutex> lock(mu_);
  const uint64_t began = attempts_;
  for (Ticket t : tickets) wanted_ = std::max(wanted_, t);
  cv_.notify_all();  // the flusher writes now
  for (Ticket t : tickets) {
    if (t == 0 || t >= next_ticket_) return InvalidArgumentError("no audit row was queued as that");
    done_cv_.wait(lock, [&] {
      return Settled(t) || (failure_.attempt > began && t >= failure_.first && t <= failure_.last);
    });
    if (!Settled(t)) {
      return UnavailableError(
          "the audit row of this request is not written yet (kept, and "
          "retried until the store accepts it): " +
          failure_.status.message());
    }
    if (Dropped(t)) {
      return UnavailableError("the audit row of this request was dropped: more than " +
                              std::to_string(max_pending_) +
                              " rows waited for the store (kenning_audit_rows_dropped_total)");
    }
  }
  return Status::Ok();
}

Status AuditBatcher::Flush() {
  std::lock_guard<std::mutex> write_lock(write_mu_);  // rows stay in order
  std::vector<Row> rows;
  {
    std::lock_guard<std::mutex> lock(mu_);
    rows.assign(std::make_move_iterator(pending_.begin()), std::make_move_iterator(pending_.end()));
    pending_.clear();
    if (rows.empty()) return Status::Ok();
    writing_first_ = rows.front().ticket;
    writing_last_ = rows.back().ticket;
  }
  std::vector<ontology::AuditEntry> entries;
  entries.reserve(rows.size());
  for (const Row& r : rows) entries.push_back(r.entry);
  // One transaction: it either wrote every row or none of them.
  auto appended = store_.AppendAudits(entries);
  std::lock_guard<std::mutex> lock(mu_);
  writing_first_ = writing_last_ = 0;
  ++attempts_;
  done_cv_.notify_all();
  if (!appended.ok()) {
    ++failed_flushes_;
    failure_ = {attempts_, rows.front().ticket, rows.back().ticket, appended.status()};
    if (failures_in_row_++ == 0) {
      std::fprintf(stderr,
                   "kenning: %zu audit rows not written, kept and retried every %lld ms: %s\n",
                   rows.size(), static_cast<long long>(interval_.count()),
                   appended.status().ToString().c_str());
    }
    pending_.insert(pending_.begin(), std::make_move_iterator(rows.begin()),
                    std::make_move_iterator(rows.end()));
    DropOverflow();
    return appended.status();
  }
  if (failures_in_row_ > 0) {
    std::fprintf(stderr, "kenning: audit rows written again after %llu failed tries\n",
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
    // After a failure, wait a full interval: a full queue, or a caller
    // waiting, must not retry in a busy loop against a full disk.
    const bool failing = failures_in_row_ > 0;
    cv_.wait_for(lock, interval_, [&] {
      return stop_ || (!failing && !pending_.empty() &&
                       (pending_.size() >= max_rows_ || pending_.front().ticket <= wanted_));
    });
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
  metric("kenning_audit_rows_written_total", "counter",
         "Batched audit rows (assessments, failed authentications) written.", written_);
  metric("kenning_audit_flush_failures_total", "counter",
         "Audit group writes the store refused; their rows were kept and retried.",
         failed_flushes_);
  metric("kenning_audit_rows_dropped_total", "counter",
         "Batched audit rows dropped because the queue passed its limit.", dropped_);
  metric("kenning_audit_rows_pending", "gauge", "Batched audit rows waiting to be written.",
         pending_.size());
  return out.str();
}

}  // namespace kenning::server
