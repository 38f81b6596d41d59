#ifndef KENNING_ONTOLOGY_AUDIT_EXPORT_H_
#define KENNING_ONTOLOGY_AUDIT_EXPORT_H_

#include <functional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "base/status_or.h"
#include "ontology/audit_record.h"
#include "ontology/store.h"

namespace kenning::ontology {

enum class AuditFormat { kNdjson, kCsv };

StatusOr<AuditFormat> ParseAuditFormat(std::string_view name);  //!< "ndjson" / "csv"

//! Every field of the row, with `details` as the stored JSON object (as a
//! string if the stored text is not JSON).
nlohmann::json AuditJson(const AuditRecord& row);
//! AuditJson(row) on one line, "\n"-terminated.
std::string AuditNdjsonLine(const AuditRecord& row);
//! RFC 4180: the header line, then one line per row (fields quoted when they
//! hold a comma, quote or line break; quotes doubled; CRLF line ends). A
//! field starting with = + - @, tab or CR is quoted with an apostrophe put
//! before it, so a spreadsheet shows it as text instead of running it.
std::string AuditCsvHeader();
std::string AuditCsvLine(const AuditRecord& row);

//! Streams the matching rows through `write`, one line per call (the CSV
//! header first), without holding the result in memory. Stops early when
//! `write` returns false.
Status ExportAudit(Store& store, const AuditFilter& filter, AuditFormat format,
                   const std::function<bool(std::string_view)>& write);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_AUDIT_EXPORT_H_
