// The audit-chain verifier over rows built from the input: each row is
// chained honestly or tampered with (seq, prev_hash, hash, or a field changed
// after hashing), and the head is the true one or a fuzzed one. Checks the
// contract of audit_chain.h: the canonical encoding is injective, an intact
// chain verifies, and a broken one fails at its first bad row.

#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "ontology/audit_chain.h"
#include "tests/fuzz/fuzz_check.h"

namespace kenning::fuzz {
namespace {

using ontology::AuditRecord;

enum class Tamper : uint8_t { kNone, kSeq, kPrevHash, kHash, kFieldAfterHashing, kCount };

std::string Field(FuzzedDataProvider& in) { return in.ConsumeRandomLengthString(24); }

AuditRecord RowFields(FuzzedDataProvider& in, int64_t seq) {
  AuditRecord row;
  row.seq = seq;
  for (std::string* f : {&row.time, &row.actor, &row.role, &row.action, &row.entity, &row.entity_id,
                         &row.outcome, &row.details_json}) {
    *f = Field(in);
  }
  return row;
}

bool SameFields(const AuditRecord& a, const AuditRecord& b) {
  return a.seq == b.seq && a.time == b.time && a.actor == b.actor && a.role == b.role &&
         a.action == b.action && a.entity == b.entity && a.entity_id == b.entity_id &&
         a.outcome == b.outcome && a.details_json == b.details_json;
}

}  // namespace
}  // namespace kenning::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kenning;
  using fuzz::Tamper;
  FuzzedDataProvider in(data, size);
  ontology::AuditChainVerifier verifier;
  std::string last_hash(ontology::kGenesisHash);
  std::optional<int64_t> first_bad;  // 1-based seq of the first row that breaks the chain
  const int64_t rows = in.ConsumeIntegralInRange<int64_t>(0, 12);
  for (int64_t seq = 1; seq <= rows; ++seq) {
    ontology::AuditRecord honest = fuzz::RowFields(in, seq);
    honest.prev_hash = last_hash;
    honest.hash = ontology::AuditRowHash(last_hash, honest);
    ontology::AuditRecord row = honest;
    switch (static_cast<Tamper>(
        in.ConsumeIntegralInRange<uint8_t>(0, static_cast<uint8_t>(Tamper::kCount) - 1))) {
      case Tamper::kSeq: row.seq = in.ConsumeIntegral<int64_t>(); break;
      case Tamper::kPrevHash: row.prev_hash = fuzz::Field(in); break;
      case Tamper::kHash: row.hash = fuzz::Field(in); break;
      case Tamper::kFieldAfterHashing: {
        const ontology::AuditRecord other = fuzz::RowFields(in, in.ConsumeIntegral<int64_t>());
        row = other;
        row.prev_hash = honest.prev_hash;
        row.hash = honest.hash;
        if (!fuzz::SameFields(other, honest)) {
          fuzz::Require(ontology::CanonicalAuditRow(other) != ontology::CanonicalAuditRow(honest),
                        "different rows have different canonical bytes");
        }
        break;
      }
      default: break;
    }
    const bool intact = row == honest;
    const bool accepted = verifier.Add(row);
    if (!first_bad && !intact) first_bad = seq;
    fuzz::Require(accepted == !first_bad, "a row is accepted while the chain is intact");
    last_hash = honest.hash;
  }
  int64_t head_rows = rows;
  std::string head_hash = last_hash;
  if (in.ConsumeBool()) head_rows = in.ConsumeIntegralInRange<int64_t>(-2, rows + 2);
  if (in.ConsumeBool()) head_hash = fuzz::Field(in);
  const ontology::AuditVerification result = verifier.Finish(head_rows, head_hash);
  fuzz::Require(result.rows == rows, "every row is counted");
  if (!first_bad) {
    if (head_rows > rows) {
      first_bad = rows + 1;
    } else if (head_rows < rows) {
      first_bad = head_rows + 1;
    } else if (head_hash != last_hash) {
      first_bad = rows;
    }
  }
  fuzz::Require(result.ok == !first_bad, "the verdict is ok exactly when the chain is intact");
  fuzz::Require(result.first_bad == first_bad, "the first bad row is the first one broken");
  return 0;
}
