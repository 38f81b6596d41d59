// SqlStore: the audit trail (append, query, verify).

#include <variant>

#include "ontology/audit_chain.h"
#include "ontology/clock.h"
#include "ontology/json_mapping.h"
#include "ontology/sql_store.h"

namespace kenning::ontology {
namespace {

constexpr std::string_view kAuditColumns =
    "seq, time, actor, role, action, entity, entity_id, outcome, details, prev_hash, hash";

AuditRecord AuditFromRow(const SqlQuery& row) {
  AuditRecord r;
  r.seq = row.Int(0);
  r.time = row.Text(1);
  r.actor = row.Text(2);
  r.role = row.Text(3);
  r.action = row.Text(4);
  r.entity = row.Text(5);
  r.entity_id = row.Text(6);
  r.outcome = row.Text(7);
  r.details_json = row.Text(8);
  r.prev_hash = row.Text(9);
  r.hash = row.Text(10);
  return r;
}

}  // namespace

StatusOr<int64_t> SqlStore::AppendAudit(const AuditEntry& entry) {
  KENNING_ASSIGN_OR_RETURN(auto seqs, AppendAudits({entry}));
  return seqs.front();
}

StatusOr<std::vector<int64_t>> SqlStore::AppendAudits(const std::vector<AuditEntry>& entries) {
  for (const AuditEntry& entry : entries) {
    if (entry.action.empty() || entry.actor.empty()) {
      return InvalidArgumentError("an audit entry needs an actor and an action");
    }
    if (!CheckJsonObject(entry.details_json, "the audit details").ok()) {
      return InvalidArgumentError("audit details must be a JSON object");
    }
    if (!entry.time.empty()) {
      auto parsed = ParseUtcMillis(entry.time);
      if (!parsed.ok() || FormatUtcMillis(*parsed) != entry.time) {
        return InvalidArgumentError("audit time '" + entry.time +
                                    "' is not UTC ISO-8601 with milliseconds, e.g. "
                                    "2024-06-01T12:00:00.000Z");
      }
    }
  }
  std::vector<int64_t> seqs;
  KENNING_RETURN_IF_ERROR(Write([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(seqs, AppendAuditsIn(db, entries.data(), entries.size()));
    return Status::Ok();
  }));
  return seqs;
}

Status SqlStore::QueryAudit(const AuditFilter& filter,
                            const std::function<bool(const AuditRecord&)>& sink) {
  std::string sql = "SELECT " + std::string(kAuditColumns) + " FROM audit_log WHERE seq > ?";
  std::vector<std::variant<int64_t, std::string>> params = {filter.after_seq};
  auto add = [&](const std::string& value, const char* condition) {
    if (value.empty()) return;
    sql += condition;
    params.emplace_back(value);
  };
  add(filter.since, " AND time >= ?");
  add(filter.until, " AND time < ?");
  add(filter.actor, " AND actor = ?");
  if (!filter.action.empty() && filter.action.back() == '.') {
    sql += " AND substr(action, 1, ?) = ?";
    params.emplace_back(static_cast<int64_t>(filter.action.size()));
    params.emplace_back(filter.action);
  } else {
    add(filter.action, " AND action = ?");
  }
  add(filter.entity, " AND entity = ?");
  add(filter.entity_id, " AND entity_id = ?");
  sql += " ORDER BY seq";
  if (filter.limit) {
    sql += " LIMIT ?";
    params.emplace_back(*filter.limit);
  }
  return Read([&](SqlConnection& db) -> Status {
    KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare(sql));
    for (size_t i = 0; i < params.size(); ++i) {
      std::visit([&](const auto& v) { stmt.Bind(static_cast<int>(i + 1), v); }, params[i]);
    }
    while (true) {
      KENNING_ASSIGN_OR_RETURN(bool row, stmt.Step());
      if (!row || !sink(AuditFromRow(stmt))) return Status::Ok();
    }
  });
}

StatusOr<AuditVerification> SqlStore::VerifyAudit() {
  AuditVerification result;
  KENNING_RETURN_IF_ERROR(Read([&](SqlConnection& db) -> Status {
    int64_t head_rows = 0;
    std::string head_hash(kGenesisHash);
    {
      KENNING_ASSIGN_OR_RETURN(auto head,
                               db.Prepare("SELECT rows, hash FROM audit_head WHERE id = 1"));
      KENNING_ASSIGN_OR_RETURN(bool found, head.Step());
      if (found) {
        head_rows = head.Int(0);
        head_hash = head.Text(1);
      }
    }
    KENNING_ASSIGN_OR_RETURN(auto stmt, db.Prepare("SELECT " + std::string(kAuditColumns) +
                                                   " FROM audit_log ORDER BY seq"));
    AuditChainVerifier verifier;
    KENNING_RETURN_IF_ERROR(stmt.ForEachRow([&]() -> Status {
      verifier.Add(AuditFromRow(stmt));
      return Status::Ok();
    }));
    result = verifier.Finish(head_rows, head_hash);
    return Status::Ok();
  }));
  return result;
}

}  // namespace kenning::ontology
