#ifndef KENNING_ONTOLOGY_AUDIT_RECORD_H_
#define KENNING_ONTOLOGY_AUDIT_RECORD_H_

#include <cstdint>
#include <optional>
#include <string>

namespace kenning::ontology {

//! Who performs a change: the token's name and role ("alice", "expert"), or
//! a local operator ("operator", "admin") for the command line.
struct Actor {
  std::string name;
  std::string role;
};

//! The actor for changes made on this machine's command line:
//! {"operator:<login name>", "admin"} ($USER, else "operator").
Actor LocalOperator();

//! What a caller appends (assessments) or the store writes for a change.
struct AuditEntry {
  std::string actor;
  std::string role;
  std::string action;               //!< "statement.update", "prompt.answer", "assess", ...
  std::string entity;               //!< "statement", "prompt", "robot", ...
  std::string entity_id;            //!< the id as text ("" when none)
  std::string outcome = "ok";       //!< "ok", "conflict", a status code name, ...
  std::string details_json = "{}";  //!< a JSON object; edits carry before/after
  //! When the event happened, as FormatUtcMillis writes it; empty: when the
  //! row is written. Rows appended later than their event (AuditBatcher)
  //! carry their event's time, so times may run behind seq order there.
  std::string time;
};

//! One stored, hash-chained row of the audit trail.
struct AuditRecord {
  int64_t seq = 0;   //!< 1, 2, 3, ... without gaps
  std::string time;  //!< UTC ISO-8601 with ms
  std::string actor;
  std::string role;
  std::string action;
  std::string entity;
  std::string entity_id;
  std::string outcome;
  std::string details_json;
  std::string prev_hash;  //!< hash of row seq-1 (64 '0' for the first row)
  std::string hash;       //!< see ontology/audit_chain.h

  friend bool operator==(const AuditRecord&, const AuditRecord&) = default;
};

//! Conjunction of conditions; empty strings and nullopt mean "any". Times
//! are compared as UTC ISO-8601 strings: since <= time < until.
struct AuditFilter {
  std::string since;
  std::string until;
  std::string actor;
  std::string action;  //!< exact, or a prefix ending in '.' ("statement.")
  std::string entity;
  std::string entity_id;
  int64_t after_seq = 0;  //!< only rows with seq > after_seq (paging)
  std::optional<int64_t> limit;
};

//! The outcome of walking the whole chain.
struct AuditVerification {
  bool ok = true;
  int64_t rows = 0;                  //!< rows found in the table
  std::optional<int64_t> first_bad;  //!< seq of the first row that fails (or is missing)
  std::string message;               //!< what failed, for people
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_AUDIT_RECORD_H_
