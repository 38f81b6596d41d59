#ifndef KENNING_ONTOLOGY_CHANGE_FEED_H_
#define KENNING_ONTOLOGY_CHANGE_FEED_H_

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"

namespace kenning::ontology {

//! The audit action of an assessment: a record, not a change of the store.
inline constexpr std::string_view kAssessAction = "assess";

//! A write another writer of the store committed, as its audit row names it.
//! Every mutating Store call appends one audit row in its own transaction, so
//! the audit trail is also the store's change log, in commit order.
struct StoreChange {
  int64_t seq = 0;        //!< the audit row's
  std::string action;     //!< "prompt.answer", "statement.update", ... (never "assess")
  std::string entity;     //!< "prompt", "statement", ...
  std::string entity_id;  //!< the entity's id, as text
};

//! One page of Store::ChangesAfter.
struct ChangePage {
  std::vector<StoreChange> changes;  //!< other writers' changes, oldest first
  //! Where the next page starts: the last audit row the page looked at
  //! (rows of this instance's own writes are passed over, not returned).
  int64_t last_seq = 0;
  bool more = false;  //!< the page was full: ask again at once
};

//! Wakes a process when another writer of a shared store (another kenning
//! replica on one PostgreSQL) committed a change, and carries short messages
//! between the processes (the event streams of the page). Not thread-safe
//! between Wait callers; Broadcast may run on another thread than Wait.
class ChangeSignal {
 public:
  static constexpr size_t kMaxMessage = 7000;  //!< bytes; PostgreSQL's NOTIFY takes < 8000

  virtual ~ChangeSignal() = default;
  //! Blocks up to `timeout`; true when a change may have been committed
  //! since the last call (a notification came, or the connection was lost and
  //! one may have been missed: read Store::ChangesAfter either way). The
  //! messages other processes broadcast meanwhile are appended to `messages`.
  virtual bool Wait(std::chrono::milliseconds timeout, std::vector<std::string>* messages) = 0;
  //! Sends `message` (at most kMaxMessage bytes) to every other process's
  //! signal. Best effort: a process that is not listening then never gets it.
  //! Unavailable when the database cannot be reached.
  virtual Status Broadcast(std::string_view message) = 0;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_CHANGE_FEED_H_
