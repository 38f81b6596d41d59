#include "ontology/postgres/postgres_change_signal.h"

#include <libpq-fe.h>
#include <poll.h>

#include <thread>

namespace kenning::ontology {
namespace {

constexpr std::string_view kChangesChannel = "kenning_changes";
constexpr std::string_view kMessagesChannel = "kenning_messages";
constexpr int kNoLockTimeout = 0;  // the signal's connections take no locks

Status Listen(PostgresConnection& db) {
  return db.Exec("LISTEN " + std::string(kChangesChannel) + "; LISTEN " +
                 std::string(kMessagesChannel));
}

}  // namespace

StatusOr<std::unique_ptr<PostgresChangeSignal>> PostgresChangeSignal::Open(const std::string& uri) {
  KENNING_ASSIGN_OR_RETURN(auto listener, PostgresConnection::Open(uri, kNoLockTimeout));
  KENNING_ASSIGN_OR_RETURN(auto sender, PostgresConnection::Open(uri, kNoLockTimeout));
  KENNING_RETURN_IF_ERROR(Listen(*listener));
  std::unique_ptr<PostgresChangeSignal> signal(
      new PostgresChangeSignal(std::move(listener), std::move(sender)));
  signal->sender_pid_ = PQbackendPID(signal->sender_->raw());
  return signal;
}

bool PostgresChangeSignal::Relisten() { return listener_->Reset() && Listen(*listener_).ok(); }

bool PostgresChangeSignal::Wait(std::chrono::milliseconds timeout,
                                std::vector<std::string>* messages) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    PGconn* conn = listener_->raw();
    if (!listener_->alive() || PQconsumeInput(conn) == 0) {
      // Whatever was notified while the connection was down is lost: the
      // caller reads the changes from the store either way.
      if (!Relisten()) std::this_thread::sleep_until(until);
      return true;
    }
    bool changed = false, any = false;
    const int own = sender_pid_.load();
    while (PGnotify* n = PQnotifies(conn)) {
      if (kChangesChannel == n->relname) {
        changed = any = true;
      } else if (n->be_pid != own && messages != nullptr) {
        messages->emplace_back(n->extra);
        any = true;
      }
      PQfreemem(n);
    }
    if (any) return changed;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd fd{PQsocket(conn), POLLIN, 0};
    if (poll(&fd, 1, static_cast<int>(left.count())) == 0) return false;
  }
}

Status PostgresChangeSignal::Broadcast(std::string_view message) {
  if (message.size() > kMaxMessage) {
    return InvalidArgumentError("a message between replicas is " + std::to_string(message.size()) +
                                " bytes; at most " + std::to_string(kMaxMessage) + " fit");
  }
  std::lock_guard<std::mutex> lock(sender_mu_);
  if (!sender_->alive()) {
    if (!sender_->Reset()) {
      return UnavailableError("the connection to PostgreSQL (" + sender_->Describe() +
                              ") is lost and reconnecting failed");
    }
    sender_pid_.store(PQbackendPID(sender_->raw()));
  }
  KENNING_ASSIGN_OR_RETURN(auto notify, sender_->Prepare("SELECT pg_notify(?, ?)"));
  notify.BindAll(kMessagesChannel, message);
  return notify.Step().status();
}

}  // namespace kenning::ontology
