#ifndef KENNING_ONTOLOGY_CONNECTION_POOL_H_
#define KENNING_ONTOLOGY_CONNECTION_POOL_H_

#include <cstddef>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace kenning::ontology {

//! The idle reader connections a store keeps between calls, at most
//! `max_idle`. Thread-safe; a connection taken is used by one thread.
template <typename Connection>
class ConnectionPool {
 public:
  explicit ConnectionPool(size_t max_idle) : max_idle_(max_idle) {}

  //! An idle connection, or null when none is kept (the caller opens one).
  std::unique_ptr<Connection> Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (idle_.empty()) return nullptr;
    std::unique_ptr<Connection> connection = std::move(idle_.back());
    idle_.pop_back();
    return connection;
  }
  //! Keeps `connection` for a later Take, or closes it when max_idle are kept.
  void Give(std::unique_ptr<Connection> connection) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (idle_.size() < max_idle_) idle_.push_back(std::move(connection));
  }

 private:
  std::mutex mutex_;
  const size_t max_idle_;
  std::vector<std::unique_ptr<Connection>> idle_;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_CONNECTION_POOL_H_
