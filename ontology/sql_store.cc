#include "ontology/sql_store.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <memory>

#include "ontology/audit_chain.h"
#include "ontology/change_feed.h"
#include "ontology/json_mapping.h"

namespace kenning::ontology {

namespace {

// Where the audit seqs of the changes the body running on this thread
// appends go: its caller's list (the thread that leads a group sets it for
// each body it runs); null outside Write.
thread_local std::vector<int64_t>* tls_written = nullptr;

// A group is bounded so that one slow body delays few others.
constexpr size_t kMaxGroup = 64;
// How long queued writes wait for others to share their group.
constexpr std::chrono::milliseconds kQueuedGather(5);
// Queued writes waiting at most (an observation holds its embedding, ~5 kB
// at 1,280 dimensions): past it a store that does not keep up refuses more.
constexpr size_t kMaxQueued = 10000;

// A body's status; an exception it throws (none is expected) becomes an
// error of that body alone rather than leaving its group's callers waiting.
Status RunBody(const std::function<Status(SqlConnection&)>& body, SqlConnection& db) {
  try {
    return body(db);
  } catch (const std::exception& e) {
    return InternalError(std::string("a store write failed: ") + e.what());
  }
}

}  // namespace

std::string SqlStore::Now() const { return FormatUtcMillis(clock_()); }

struct SqlStore::PendingWrite {
  const Body* body;
  std::vector<int64_t>* written;  // where the body's audit seqs go (null: not followed)
  Status status;
  bool done = false;
  std::condition_variable wake;  // done, or first in line with no group running
  // A queued write (QueueObservation) is owned by the queue and led by the
  // store's thread; it keeps its body, its caller's callback and its seqs.
  bool queued = false;
  Body own_body;
  std::function<void(const Status&)> on_done;
  std::vector<int64_t> noted;
};

SqlStore::~SqlStore() {
  if (queue_thread_.joinable()) {
    std::fprintf(stderr, "kenning: a store closed without StopQueuedWrites\n");
    std::abort();  // its thread would call the backend's destroyed connections
  }
}

Status SqlStore::GroupWrite(const Body& body) {
  PendingWrite me{&body, tls_written, Status::Ok()};
  std::unique_lock<std::mutex> lock(group_mu_);
  group_queue_.push_back(&me);
  if (queued_ > 0) queued_wake_.notify_one();  // queued writes gathering: this one waits
  // Only the writes of the group just committed and the next in line wake:
  // the others sleep on through the commits ahead of them.
  me.wake.wait(lock, [&] { return me.done || (!group_leader_ && group_queue_.front() == &me); });
  if (me.done) return me.status;
  std::vector<std::unique_ptr<PendingWrite>> finished = LeadGroup(lock, &me);
  lock.unlock();
  FinishQueued(std::move(finished));
  return me.status;
}

std::vector<std::unique_ptr<SqlStore::PendingWrite>> SqlStore::LeadGroup(
    std::unique_lock<std::mutex>& lock, const PendingWrite* self) {
  group_leader_ = true;  // this write (or the thread of queued ones) leads, first in line first
  const size_t n = std::min(kMaxGroup, group_queue_.size());
  std::vector<PendingWrite*> group(group_queue_.begin(), group_queue_.begin() + n);
  group_queue_.erase(group_queue_.begin(), group_queue_.begin() + n);
  lock.unlock();
  RunGroup(group);
  lock.lock();
  group_leader_ = false;
  std::vector<std::unique_ptr<PendingWrite>> finished;
  for (PendingWrite* w : group) {
    w->done = true;
    if (w->queued) {
      --queued_;
      finished.emplace_back(w);
    } else if (w != self) {
      w->wake.notify_one();
    }
  }
  if (!group_queue_.empty()) {
    if (group_queue_.front()->queued) {
      queued_wake_.notify_one();
    } else {
      group_queue_.front()->wake.notify_one();
    }
  }
  if (stop_queued_ && queued_ == 0) queued_wake_.notify_one();
  return finished;
}

void SqlStore::FinishQueued(std::vector<std::unique_ptr<PendingWrite>> finished) {
  for (const std::unique_ptr<PendingWrite>& w : finished) {
    if (w->status.ok() && !w->noted.empty()) {
      std::lock_guard<std::mutex> lock(own_mu_);
      own_.insert(w->noted.begin(), w->noted.end());
    }
    if (w->on_done) w->on_done(w->status);
  }
}

void SqlStore::QueueLoop() {
  std::unique_lock<std::mutex> lock(group_mu_);
  while (true) {
    queued_wake_.wait(lock, [&] {
      return (stop_queued_ && queued_ == 0) ||
             (!group_leader_ && !group_queue_.empty() && group_queue_.front()->queued);
    });
    if (queued_ == 0 && stop_queued_) return;
    // Queued writes alone wait a moment for more to share their commit (one
    // flush to disk, and the pages they share written once); a write someone
    // waits for ends the wait.
    queued_wake_.wait_for(lock, kQueuedGather, [&] {
      return stop_queued_ || group_queue_.size() >= kMaxGroup || group_queue_.size() > queued_;
    });
    if (group_leader_ || group_queue_.empty() || !group_queue_.front()->queued) continue;
    std::vector<std::unique_ptr<PendingWrite>> finished = LeadGroup(lock, nullptr);
    lock.unlock();
    FinishQueued(std::move(finished));
    lock.lock();
  }
}

Status SqlStore::QueueWrite(Body body, std::function<void(const Status&)> done) {
  auto w = std::make_unique<PendingWrite>();
  w->queued = true;
  w->own_body = std::move(body);
  w->on_done = std::move(done);
  w->body = &w->own_body;
  w->written = following_.load(std::memory_order_relaxed) ? &w->noted : nullptr;
  std::unique_lock<std::mutex> lock(group_mu_);
  if (stop_queued_) {  // closing: written now, on the caller's thread
    lock.unlock();
    const Status status = WriteTransactionNoting(w->own_body);
    if (w->on_done) w->on_done(status);
    return Status::Ok();
  }
  if (queued_ >= kMaxQueued) {
    return UnavailableError("the store is " + std::to_string(queued_) +
                            " queued writes behind and takes no more until it catches up; "
                            "send the frame again later");
  }
  if (!queue_thread_.joinable()) queue_thread_ = std::thread([this] { QueueLoop(); });
  const bool first = group_queue_.empty() && !group_leader_;
  group_queue_.push_back(w.release());
  ++queued_;
  const bool full = group_queue_.size() >= kMaxGroup;  // ends a gathering wait
  lock.unlock();
  if (first || full) queued_wake_.notify_one();
  return Status::Ok();
}

void SqlStore::StopQueuedWrites() {
  {
    std::lock_guard<std::mutex> lock(group_mu_);
    stop_queued_ = true;
  }
  queued_wake_.notify_one();
  if (queue_thread_.joinable()) queue_thread_.join();
}

void SqlStore::RunGroup(const std::vector<PendingWrite*>& group) {
  std::vector<int64_t>* const own = tls_written;
  const Status committed = WriteTransaction([&](SqlConnection& db) -> Status {
    for (PendingWrite* w : group) {
      KENNING_RETURN_IF_ERROR(db.Exec("SAVEPOINT kenning_write"));
      tls_written = w->written;
      const size_t noted = w->written != nullptr ? w->written->size() : 0;
      w->status = RunBody(*w->body, db);
      if (w->status.ok()) {
        KENNING_RETURN_IF_ERROR(db.Exec("RELEASE SAVEPOINT kenning_write"));
      } else {
        if (w->written != nullptr) w->written->resize(noted);
        KENNING_RETURN_IF_ERROR(
            db.Exec("ROLLBACK TO SAVEPOINT kenning_write; RELEASE SAVEPOINT kenning_write"));
      }
    }
    return Status::Ok();
  });
  tls_written = own;
  if (committed.ok()) return;
  // Nothing of the group was written: a body that succeeded gets the commit's error.
  for (PendingWrite* w : group) {
    if (w->status.ok()) w->status = committed;
  }
}

Status SqlStore::WriteTransactionNoting(const Body& body) {
  if (!following_.load(std::memory_order_relaxed)) return GroupWrite(body);
  std::vector<int64_t> written;
  tls_written = &written;
  Status status = GroupWrite(body);
  tls_written = nullptr;
  if (status.ok() && !written.empty()) {
    std::lock_guard<std::mutex> lock(own_mu_);
    own_.insert(written.begin(), written.end());
  }
  return status;
}

Status SqlStore::Write(const Body& body, const AuditEntry* failure) {
  Status status = WriteTransactionNoting(body);
  if (!status.ok() && failure != nullptr && status.code() == StatusCode::kConflict) {
    AuditEntry entry = *failure;
    entry.outcome = std::string(StatusCodeName(status.code()));
    entry.details_json = DumpJson({{"error", status.message()}});
    // Best effort: the caller gets the original conflict either way.
    (void)WriteTransactionNoting(
        [&](SqlConnection& db) { return AppendAuditIn(db, entry).status(); });
  }
  return status;
}

StatusOr<int64_t> SqlStore::AppendAuditIn(SqlConnection& db, const AuditEntry& entry) {
  KENNING_ASSIGN_OR_RETURN(std::vector<int64_t> seqs, AppendAuditsIn(db, &entry, 1));
  return seqs.front();
}

StatusOr<std::vector<int64_t>> SqlStore::AppendAuditsIn(SqlConnection& db,
                                                        const AuditEntry* entries, size_t n) {
  std::vector<AuditRecord> rows(n);
  {
    KENNING_ASSIGN_OR_RETURN(auto head,
                             db.PrepareCached("SELECT rows, hash FROM audit_head WHERE id = 1"));
    KENNING_ASSIGN_OR_RETURN(bool found, head.Step());
    if (!found) return DataLossError("the audit head is missing; run 'kenning audit verify'");
    int64_t seq = head.Int(0);
    std::string prev_hash = head.Text(1);
    const std::string now = Now();
    for (size_t i = 0; i < n; ++i) {
      const AuditEntry& entry = entries[i];
      AuditRecord& row = rows[i];
      row.seq = ++seq;
      row.prev_hash = std::move(prev_hash);
      row.time = entry.time.empty() ? now : entry.time;
      row.actor = entry.actor;
      row.role = entry.role;
      row.action = entry.action;
      row.entity = entry.entity;
      row.entity_id = entry.entity_id;
      row.outcome = entry.outcome;
      row.details_json = entry.details_json;
      row.hash = AuditRowHash(row.prev_hash, row);
      prev_hash = row.hash;
    }
  }
  // Several rows a statement: a group of assessments is a few round trips to
  // the database rather than three a row.
  constexpr size_t kRowsPerInsert = 64;  // 11 parameters a row, far below either engine's limit
  constexpr std::string_view kInsert =
      "INSERT INTO audit_log (seq, time, actor, role, action, entity, entity_id, outcome, "
      "details, prev_hash, hash) VALUES ";
  for (size_t first = 0; first < n; first += kRowsPerInsert) {
    const size_t count = std::min(kRowsPerInsert, n - first);
    std::string sql(kInsert);
    for (size_t i = 0; i < count; ++i)
      sql += i == 0 ? "(?,?,?,?,?,?,?,?,?,?,?)" : ",(?,?,?,?,?,?,?,?,?,?,?)";
    KENNING_ASSIGN_OR_RETURN(auto insert, db.PrepareCached(sql));
    for (size_t i = 0; i < count; ++i) {
      const AuditRecord& row = rows[first + i];
      insert.BindFrom(static_cast<int>(1 + 11 * i), row.seq, row.time, row.actor, row.role,
                      row.action, row.entity, row.entity_id, row.outcome, row.details_json,
                      row.prev_hash, row.hash);
    }
    KENNING_RETURN_IF_ERROR(insert.Run());
  }
  std::vector<int64_t> seqs;
  seqs.reserve(n);
  for (const AuditRecord& row : rows) {
    seqs.push_back(row.seq);
    if (tls_written != nullptr && row.action != kAssessAction) tls_written->push_back(row.seq);
  }
  if (n == 0) return seqs;
  KENNING_ASSIGN_OR_RETURN(
      auto update, db.PrepareCached("UPDATE audit_head SET rows = ?, hash = ? WHERE id = 1"));
  update.BindAll(rows.back().seq, rows.back().hash);
  KENNING_RETURN_IF_ERROR(update.Run());
  return seqs;
}

}  // namespace kenning::ontology
