// The audit trail read as the store's change log (Store::ChangesAfter).
#include <algorithm>

#include "ontology/sql_store.h"

namespace kenning::ontology {

StatusOr<int64_t> SqlStore::AuditHeadSeq() {
  following_.store(true);
  return ReadValue([](SqlConnection& db) -> StatusOr<int64_t> {
    KENNING_ASSIGN_OR_RETURN(auto head, db.Prepare("SELECT rows FROM audit_head WHERE id = 1"));
    KENNING_ASSIGN_OR_RETURN(bool found, head.Step());
    return found ? head.Int(0) : int64_t{0};
  });
}

StatusOr<ChangePage> SqlStore::ChangesAfter(int64_t after_seq, size_t limit) {
  following_.store(true);
  const size_t rows_at_most = std::max<size_t>(limit, 1);
  ChangePage page;
  page.last_seq = after_seq;
  std::vector<StoreChange> rows;
  KENNING_RETURN_IF_ERROR(Read([&](SqlConnection& db) -> Status {
    rows.clear();
    KENNING_ASSIGN_OR_RETURN(auto stmt,
                             db.Prepare("SELECT seq, action, entity, entity_id FROM audit_log "
                                        "WHERE seq > ? AND action <> ? ORDER BY seq LIMIT ?"));
    stmt.BindAll(after_seq, kAssessAction, static_cast<int64_t>(rows_at_most));
    return stmt.ForEachRow([&]() -> Status {
      rows.push_back({stmt.Int(0), stmt.Text(1), stmt.Text(2), stmt.Text(3)});
      return Status::Ok();
    });
  }));
  page.more = rows.size() >= rows_at_most;
  if (!rows.empty()) page.last_seq = rows.back().seq;
  std::lock_guard<std::mutex> lock(own_mu_);
  for (StoreChange& row : rows) {
    if (own_.erase(row.seq) == 0) page.changes.push_back(std::move(row));
  }
  // Own rows at or below the cursor were rolled past (or never come back).
  own_.erase(own_.begin(), own_.upper_bound(page.last_seq));
  return page;
}

}  // namespace kenning::ontology
