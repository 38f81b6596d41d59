#ifndef KENNING_SERVER_FLEET_SYNC_H_
#define KENNING_SERVER_FLEET_SYNC_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ontology/change_feed.h"
#include "server/api.h"

namespace kenning::server {

struct FleetSyncOptions {
  //! How long one wait for a change lasts: without a signal (SQLite) the
  //! store is read this often; it also bounds how long stopping takes.
  std::chrono::milliseconds poll{200};
  //! How often this replica's events go out to the others, at most.
  std::chrono::milliseconds forward_tick{100};
};

//! Keeps one kenning process in step with the others that share its store
//! (replicas on one PostgreSQL; on SQLite, the command line writing beside
//! the server). Two threads:
//! - Follow reads the store's change log (Store::ChangesAfter: the audit
//!   rows of writes, durable and in commit order), woken by the store's
//!   ChangeSignal or by polling, and applies it: knowledge edits rebuild the
//!   model, a prompt raised elsewhere is open here for frames to join, an
//!   answer or retraction elsewhere rebuilds that skill's memory and wakes
//!   this replica's long-polls on the prompt, a revoked token is dropped
//!   from the cache. A change that cannot be applied (the database is down)
//!   is retried until it is.
//! - Forward sends this replica's events to the others over the signal
//!   (each robot's latest assessment per tick, as an event stream does) and
//!   publishes theirs on this replica's EventBus, marked remote so that they
//!   are not sent on again. Events are best effort, as in one process: a
//!   replica that is down misses them; the state they describe is in the
//!   store.
//! Thread-safe; destroy it before the ApiState it was given.
class FleetSync {
 public:
  //! Follows the changes committed after audit row `from_seq` (the head as
  //! read before the service loaded the store, so nothing in between is
  //! missed; what is applied twice is applied the same). `signal` may be
  //! null: then the store is polled and no events are exchanged.
  FleetSync(ApiState& state, std::unique_ptr<ontology::ChangeSignal> signal, int64_t from_seq,
            FleetSyncOptions options = {});
  ~FleetSync();
  FleetSync(const FleetSync&) = delete;
  FleetSync& operator=(const FleetSync&) = delete;

  //! Stops both threads (idempotent).
  void Stop();
  //! True once every change committed before the start is applied.
  bool caught_up() const { return caught_up_.load(); }
  //! This replica's own knowledge edit is stored but rebuilding the model
  //! from it failed (the database went away meanwhile): Follow rebuilds it
  //! until that works. Its own changes never come back through the log.
  void ReloadKnowledgeLater() { reload_.store(true); }

 private:
  void Follow();
  void Forward();
  // Reads and applies every change after cursor_; false when one failed.
  bool CatchUp();
  Status Apply(const std::vector<ontology::StoreChange>& changes);
  void Receive(const std::vector<std::string>& messages);

  ApiState& state_;
  std::unique_ptr<ontology::ChangeSignal> signal_;
  const FleetSyncOptions options_;
  int64_t cursor_;        // Follow's own
  bool failing_ = false;  // Follow's own: the last attempt to apply failed
  std::atomic<bool> caught_up_{false};
  std::atomic<bool> reload_{false};
  std::atomic<bool> stop_{false};
  struct Counts {
    std::atomic<int64_t> changes{0}, failures{0}, sent{0}, received{0}, dropped{0};
  };
  std::shared_ptr<Counts> counts_;  // shared with /metrics, which may outlive this
  std::mutex poll_mu_;
  std::condition_variable poll_cv_;  // ends a poll's sleep at Stop
  std::thread follow_, forward_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_FLEET_SYNC_H_
