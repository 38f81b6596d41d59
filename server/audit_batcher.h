#ifndef KENNING_SERVER_AUDIT_BATCHER_H_
#define KENNING_SERVER_AUDIT_BATCHER_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "ontology/audit_record.h"
#include "ontology/clock.h"
#include "ontology/store.h"

namespace kenning::server {

//! Appends audit rows the store does not write by itself (assessments,
//! failed authentications) in groups: one synchronous commit costs a few ms,
//! so a transaction per row would cap the service at a few hundred rows a
//! second; a group costs ~0.1 ms a row. Every row carries the time of its
//! event, taken when it is added, however much later it is written.
//!
//! Acknowledgement (a group commit): a caller that must not acknowledge its
//! event before the row is on disk — an assessment's response — waits with
//! WaitWritten. The flusher then commits at once, and every row added
//! meanwhile, from any thread, shares that transaction, so a wait costs
//! about one commit (plus the one in progress), never the timer. Rows no one
//! waits for are written with the next group, at most `interval` after they
//! were added or once `max_rows` are queued, and by Flush and the destructor.
//!
//! A group the store refuses (a full disk) is one transaction, so none of it
//! was written: its rows go back to the front of the queue and are retried,
//! in order, every `interval` (one log line when writing stops and one when
//! it resumes); a caller waiting for one of them gets the store's error.
//! Past `max_pending` queued rows the oldest are dropped, counted and logged,
//! so an outage cannot exhaust memory. Changes (answers, edits) never go
//! through here: the store writes their rows in the same transaction as the
//! change. Thread-safe.
class AuditBatcher {
 public:
  using Ticket = uint64_t;  //!< a row's place in the queue: 1, 2, 3, ...

  AuditBatcher(ontology::Store& store,
               std::chrono::milliseconds interval = std::chrono::milliseconds(200),
               size_t max_rows = 512, size_t max_pending = 200000,
               ontology::Clock clock = ontology::NowUnixMillis);
  ~AuditBatcher();

  //! Queues a row, its time (AuditEntry::time) set to now unless given.
  Ticket Add(ontology::AuditEntry entry);
  //! Blocks until every row in `tickets` (from Add) is written, starting the
  //! write at once. OK once they are; else Unavailable: with the store's
  //! error from the first write that held one of them and failed after the
  //! wait began (that row stays queued and is written once, later), or for a
  //! row dropped past max_pending.
  Status WaitWritten(const std::vector<Ticket>& tickets);
  //! Writes everything pending now; the store's status of the write.
  Status Flush();
  uint64_t written() const;         //!< rows written
  uint64_t failed_flushes() const;  //!< group writes the store refused (rows kept)
  uint64_t dropped() const;         //!< rows dropped past max_pending (logged)
  size_t pending() const;           //!< rows waiting to be written
  //! The counters above as Prometheus text.
  std::string RenderMetrics() const;

 private:
  struct Row {
    Ticket ticket;
    ontology::AuditEntry entry;
  };
  //! The last group write the store refused: its rows and error.
  struct Failure {
    uint64_t attempt = 0;  // attempts_ when it ended; 0: none yet
    Ticket first = 0, last = 0;
    Status status;
  };

  void Loop();
  //! Drops the oldest rows past max_pending_; mu_ held.
  void DropOverflow();
  //! Whether `t` is neither queued nor being written; mu_ held.
  bool Settled(Ticket t) const;
  bool Dropped(Ticket t) const;

  ontology::Store& store_;
  const std::chrono::milliseconds interval_;
  const size_t max_rows_;
  const size_t max_pending_;
  const ontology::Clock clock_;
  mutable std::mutex mu_;
  std::mutex write_mu_;              // one group write at a time: rows stay in order
  std::condition_variable cv_;       // wakes the flusher
  std::condition_variable done_cv_;  // wakes waiters after every group write
  std::deque<Row> pending_;          // consecutive tickets, oldest first
  Ticket next_ticket_ = 1;
  Ticket writing_first_ = 0, writing_last_ = 0;  // the group being written (0: none)
  Ticket wanted_ = 0;                            // the newest ticket someone waits for
  uint64_t attempts_ = 0;                        // group writes finished
  Failure failure_;
  std::deque<std::pair<Ticket, Ticket>> dropped_ranges_;  // the most recent drops
  bool stop_ = false;
  bool dropping_ = false;  // logged the first drop since the last good write
  uint64_t written_ = 0, failed_flushes_ = 0, dropped_ = 0;
  uint64_t failures_in_row_ = 0;  // failed flushes since the last good one
  std::thread thread_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_AUDIT_BATCHER_H_
