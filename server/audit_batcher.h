#ifndef KENNING_SERVER_AUDIT_BATCHER_H_
#define KENNING_SERVER_AUDIT_BATCHER_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "ontology/audit_record.h"
#include "ontology/store.h"

namespace kenning::server {

//! Appends assessment audit rows in groups: one synchronous commit costs
//! ~5 ms, so a row per assessment would cap the service near 200/s; a group
//! of up to `max_rows`, written at most `interval` after its first row,
//! costs ~0.1 ms a row. Rows still pending are written by Flush and by the
//! destructor. Changes (answers, edits) never go through here: the store
//! writes their rows in the same transaction as the change. Thread-safe.
class AuditBatcher {
 public:
  AuditBatcher(ontology::Store& store,
               std::chrono::milliseconds interval = std::chrono::milliseconds(200),
               size_t max_rows = 512);
  ~AuditBatcher();

  void Add(ontology::AuditEntry entry);
  //! Writes everything pending now; the store's status of the last write.
  Status Flush();
  uint64_t written() const;
  uint64_t failed() const;  //!< rows the store refused (logged, counted)

 private:
  void Loop();
  ontology::Store& store_;
  const std::chrono::milliseconds interval_;
  const size_t max_rows_;
  mutable std::mutex mu_;
  std::mutex write_mu_;
  std::condition_variable cv_;
  std::vector<ontology::AuditEntry> pending_;
  bool stop_ = false;
  uint64_t written_ = 0, failed_ = 0;
  std::thread thread_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_AUDIT_BATCHER_H_
