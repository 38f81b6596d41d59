#ifndef KENNING_SERVER_AUDIT_BATCHER_H_
#define KENNING_SERVER_AUDIT_BATCHER_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ontology/audit_record.h"
#include "ontology/store.h"

namespace kenning::server {

//! Appends assessment audit rows in groups: one synchronous commit costs
//! ~5 ms, so a row per assessment would cap the service near 200/s; a group
//! of up to `max_rows`, written at most `interval` after its first row,
//! costs ~0.1 ms a row. Rows still pending are written by Flush and by the
//! destructor. A group the store refuses (a full disk) is one transaction,
//! so none of it was written: its rows go back to the front of the queue and
//! are retried, in order, on the next flush (one log line when writing stops
//! and one when it resumes). Past `max_pending` queued rows the oldest are
//! dropped, counted and logged, so an outage cannot exhaust memory. Changes
//! (answers, edits) never go through here: the store writes their rows in
//! the same transaction as the change. Thread-safe.
class AuditBatcher {
 public:
  AuditBatcher(ontology::Store& store,
               std::chrono::milliseconds interval = std::chrono::milliseconds(200),
               size_t max_rows = 512, size_t max_pending = 200000);
  ~AuditBatcher();

  void Add(ontology::AuditEntry entry);
  //! Writes everything pending now; the store's status of the write.
  Status Flush();
  uint64_t written() const;         //!< rows written
  uint64_t failed_flushes() const;  //!< group writes the store refused (rows kept)
  uint64_t dropped() const;         //!< rows dropped past max_pending (logged)
  size_t pending() const;           //!< rows waiting to be written
  //! The counters above as Prometheus text.
  std::string RenderMetrics() const;

 private:
  void Loop();
  //! Drops the oldest rows past max_pending_; mu_ held.
  void DropOverflow();
  ontology::Store& store_;
  const std::chrono::milliseconds interval_;
  const size_t max_rows_;
  const size_t max_pending_;
  mutable std::mutex mu_;
  std::mutex write_mu_;
  std::condition_variable cv_;
  std::deque<ontology::AuditEntry> pending_;
  bool stop_ = false;
  bool dropping_ = false;  // logged the first drop since the last good write
  uint64_t written_ = 0, failed_flushes_ = 0, dropped_ = 0;
  uint64_t failures_in_row_ = 0;  // failed flushes since the last good one
  std::thread thread_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_AUDIT_BATCHER_H_
