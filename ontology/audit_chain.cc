#include "ontology/audit_chain.h"

#include "base/sha256.h"

namespace kenning::ontology {
namespace {

void AppendField(std::string* out, std::string_view field) {
  *out += std::to_string(field.size());
  out->push_back(':');
  out->append(field);
  out->push_back('\n');
}

}  // namespace

std::string CanonicalAuditRow(const AuditRecord& row) {
  std::string out;
  out.reserve(128 + row.details_json.size());
  AppendField(&out, std::to_string(row.seq));
  for (const std::string* field : {&row.time, &row.actor, &row.role, &row.action, &row.entity,
                                   &row.entity_id, &row.outcome, &row.details_json}) {
    AppendField(&out, *field);
  }
  return out;
}

std::string AuditRowHash(std::string_view prev_hash, const AuditRecord& row) {
  Sha256 sha;
  sha.Update(prev_hash);
  sha.Update(CanonicalAuditRow(row));
  return HexEncode(sha.Final());
}

void AuditChainVerifier::Fail(int64_t seq, std::string message) {
  if (!result_.ok) return;
  result_.ok = false;
  result_.first_bad = seq;
  result_.message = std::move(message);
}

bool AuditChainVerifier::Add(const AuditRecord& row) {
  ++result_.rows;
  if (!result_.ok) return false;
  if (row.seq != expected_seq_) {
    Fail(expected_seq_, "row " + std::to_string(expected_seq_) + " is missing (found row " +
                            std::to_string(row.seq) + " in its place)");
    return false;
  }
  if (row.prev_hash != last_hash_) {
    Fail(row.seq, "row " + std::to_string(row.seq) +
                      " does not link to the row before it (prev_hash differs)");
    return false;
  }
  std::string hash = AuditRowHash(last_hash_, row);
  if (hash != row.hash) {
    Fail(row.seq, "row " + std::to_string(row.seq) + " was altered (its hash does not match)");
    return false;
  }
  last_hash_ = std::move(hash);
  ++expected_seq_;
  return true;
}

AuditVerification AuditChainVerifier::Finish(int64_t head_rows, std::string_view head_hash) {
  if (result_.ok) {
    int64_t last = expected_seq_ - 1;
    if (head_rows > last) {
      Fail(last + 1, "rows " + std::to_string(last + 1) + ".." + std::to_string(head_rows) +
                         " are missing from the end of the trail");
    } else if (head_rows < last) {
      Fail(head_rows + 1, "the trail has " + std::to_string(last) + " rows but the head records " +
                              std::to_string(head_rows) + "; the head was altered");
    } else if (head_hash != last_hash_) {
      Fail(last, "the last row's hash differs from the recorded head");
    }
  }
  if (result_.ok) result_.message = "audit chain intact: " + std::to_string(result_.rows) + " rows";
  return result_;
}

}  // namespace kenning::ontology
