#ifndef KENNING_ONTOLOGY_AUDIT_CHAIN_H_
#define KENNING_ONTOLOGY_AUDIT_CHAIN_H_

// The audit trail's hash chain.
//
// Canonical serialisation of a row: the nine fields
//   seq, time, actor, role, action, entity, entity_id, outcome, details_json
// in this order, each written as <decimal byte length> ':' <bytes> '\n'
// (seq as its decimal text), e.g. "1:7\n24:2024-05-01T12:00:00.000Z\n...".
// The length prefix makes the encoding injective: no two different rows
// serialise to the same bytes, whatever characters the fields hold.
//
//   hash(row) = lower-case hex SHA-256( prev_hash ‖ canonical(row) )
//
// where prev_hash is the 64-character hex hash of row seq-1, and
// kGenesisHash (64 '0') for seq 1. Because seq is hashed, moving, deleting or
// reordering rows breaks the chain; the store also keeps (rows, last hash) in
// a separate head table updated in the same transaction, so removing rows from
// the tail is detected as well.

#include <string>
#include <string_view>

#include "ontology/audit_record.h"

namespace kenning::ontology {

inline constexpr std::string_view kGenesisHash =
    "0000000000000000000000000000000000000000000000000000000000000000";

//! The canonical bytes of a row (prev_hash and hash are not part of them).
std::string CanonicalAuditRow(const AuditRecord& row);

//! hex SHA-256(prev_hash ‖ CanonicalAuditRow(row)).
std::string AuditRowHash(std::string_view prev_hash, const AuditRecord& row);

//! Walks rows in the order given and checks them one by one. Feed rows in
//! seq order, then call Finish with the head the store recorded.
class AuditChainVerifier {
 public:
  //! False (and records the failure) when the row breaks the chain.
  bool Add(const AuditRecord& row);
  //! Compares the end of the chain with the recorded head.
  AuditVerification Finish(int64_t head_rows, std::string_view head_hash);

 private:
  void Fail(int64_t seq, std::string message);

  AuditVerification result_;
  std::string last_hash_ = std::string(kGenesisHash);
  int64_t expected_seq_ = 1;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_AUDIT_CHAIN_H_
