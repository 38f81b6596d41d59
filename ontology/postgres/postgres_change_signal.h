#ifndef KENNING_ONTOLOGY_POSTGRES_POSTGRES_CHANGE_SIGNAL_H_
#define KENNING_ONTOLOGY_POSTGRES_POSTGRES_CHANGE_SIGNAL_H_

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "base/status_or.h"
#include "ontology/change_feed.h"
#include "ontology/postgres/postgres_connection.h"

namespace kenning::ontology {

//! ChangeSignal over PostgreSQL's LISTEN/NOTIFY. The schema's trigger on
//! the audit trail notifies channel "kenning_changes" from every write
//! transaction that appends a row other than an assessment's, delivered at
//! its commit; Broadcast notifies "kenning_messages". One connection listens
//! (Wait), another sends (Broadcast, under a mutex), so the two may run on
//! different threads; a process's own messages are recognised by the sending
//! connection's backend and not returned.
class PostgresChangeSignal final : public ChangeSignal {
 public:
  static StatusOr<std::unique_ptr<PostgresChangeSignal>> Open(const std::string& uri);

  bool Wait(std::chrono::milliseconds timeout, std::vector<std::string>* messages) override;
  Status Broadcast(std::string_view message) override;

 private:
  PostgresChangeSignal(std::unique_ptr<PostgresConnection> listener,
                       std::unique_ptr<PostgresConnection> sender)
      : listener_(std::move(listener)), sender_(std::move(sender)) {}
  // Reconnects the listener and listens again; false when it cannot.
  bool Relisten();

  std::unique_ptr<PostgresConnection> listener_;
  std::mutex sender_mu_;
  std::unique_ptr<PostgresConnection> sender_;  // guarded by sender_mu_
  std::atomic<int> sender_pid_{0};              // its backend's process id
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_POSTGRES_POSTGRES_CHANGE_SIGNAL_H_
