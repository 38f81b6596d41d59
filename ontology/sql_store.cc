#include "ontology/sql_store.h"

#include "ontology/audit_chain.h"
#include "ontology/change_feed.h"
#include "ontology/json_mapping.h"

namespace kenning::ontology {

namespace {

// The audit seqs of changes the write transaction running on this thread
// appended (a body runs on its caller's thread); null outside Write.
thread_local std::vector<int64_t>* tls_written = nullptr;

}  // namespace

std::string SqlStore::Now() const { return FormatUtcMillis(clock_()); }

Status SqlStore::WriteTransactionNoting(const Body& body) {
  if (!following_.load(std::memory_order_relaxed)) return WriteTransaction(body);
  std::vector<int64_t> written;
  tls_written = &written;
  Status status = WriteTransaction([&](SqlConnection& db) {
    written.clear();  // a backend may run the body again after a retry
    return body(db);
  });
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
  AuditRecord row;
  {
    KENNING_ASSIGN_OR_RETURN(auto head,
                             db.PrepareCached("SELECT rows, hash FROM audit_head WHERE id = 1"));
    KENNING_ASSIGN_OR_RETURN(bool found, head.Step());
    if (!found) return DataLossError("the audit head is missing; run 'kenning audit verify'");
    row.seq = head.Int(0) + 1;
    row.prev_hash = head.Text(1);
  }
  row.time = entry.time.empty() ? Now() : entry.time;
  row.actor = entry.actor;
  row.role = entry.role;
  row.action = entry.action;
  row.entity = entry.entity;
  row.entity_id = entry.entity_id;
  row.outcome = entry.outcome;
  row.details_json = entry.details_json;
  row.hash = AuditRowHash(row.prev_hash, row);
  KENNING_ASSIGN_OR_RETURN(
      auto insert,
      db.PrepareCached(
          "INSERT INTO audit_log (seq, time, actor, role, action, entity, entity_id, "
          "outcome, details, prev_hash, hash) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"));
  insert.BindAll(row.seq, row.time, row.actor, row.role, row.action, row.entity, row.entity_id,
                 row.outcome, row.details_json, row.prev_hash, row.hash);
  KENNING_RETURN_IF_ERROR(insert.Run());
  KENNING_ASSIGN_OR_RETURN(
      auto update, db.PrepareCached("UPDATE audit_head SET rows = ?, hash = ? WHERE id = 1"));
  update.BindAll(row.seq, row.hash);
  KENNING_RETURN_IF_ERROR(update.Run());
  if (tls_written != nullptr && row.action != kAssessAction) tls_written->push_back(row.seq);
  return row.seq;
}

}  // namespace kenning::ontology
