#include "ontology/audit_export.h"

#include "ontology/json_mapping.h"

namespace kenning::ontology {
namespace {

// A spreadsheet may read a cell that starts with = + - @, a tab or a CR as a
// formula; such a cell gets quotes and a leading apostrophe, as OWASP's
// CSV-injection guidance says. The NDJSON export keeps the exact text.
bool ReadAsFormula(std::string_view field) {
  return !field.empty() &&
         std::string_view("=+-@\t\r").find(field.front()) != std::string_view::npos;
}

void AppendCsvField(std::string* out, std::string_view field) {
  const bool formula = ReadAsFormula(field);
  if (!formula && field.find_first_of(",\"\r\n") == std::string_view::npos) {
    out->append(field);
    return;
  }
  out->push_back('"');
  if (formula) out->push_back('\'');
  for (char c : field) {
    if (c == '"') out->push_back('"');
    out->push_back(c);
  }
  out->push_back('"');
}

}  // namespace

StatusOr<AuditFormat> ParseAuditFormat(std::string_view name) {
  if (name == "ndjson") return AuditFormat::kNdjson;
  if (name == "csv") return AuditFormat::kCsv;
  return InvalidArgumentError("unknown audit export format '" + std::string(name) +
                              "'; use ndjson or csv");
}

nlohmann::json AuditJson(const AuditRecord& row) {
  auto parsed = ParseJson(row.details_json, "audit details");
  nlohmann::json details = parsed.ok() ? *std::move(parsed) : nlohmann::json(row.details_json);
  nlohmann::json j = {{"seq", row.seq},
                      {"time", row.time},
                      {"actor", row.actor},
                      {"role", row.role},
                      {"action", row.action},
                      {"entity", row.entity},
                      {"entity_id", row.entity_id},
                      {"outcome", row.outcome},
                      {"details", details},
                      {"prev_hash", row.prev_hash},
                      {"hash", row.hash}};
  return j;
}

std::string AuditNdjsonLine(const AuditRecord& row) { return DumpJson(AuditJson(row)) + "\n"; }

std::string AuditCsvHeader() {
  return "seq,time,actor,role,action,entity,entity_id,outcome,details,prev_hash,hash\r\n";
}

std::string AuditCsvLine(const AuditRecord& row) {
  std::string out = std::to_string(row.seq);
  for (const std::string* field :
       {&row.time, &row.actor, &row.role, &row.action, &row.entity, &row.entity_id, &row.outcome,
        &row.details_json, &row.prev_hash, &row.hash}) {
    out.push_back(',');
    AppendCsvField(&out, *field);
  }
  out += "\r\n";
  return out;
}

Status ExportAudit(Store& store, const AuditFilter& filter, AuditFormat format,
                   const std::function<bool(std::string_view)>& write) {
  if (format == AuditFormat::kCsv && !write(AuditCsvHeader())) return Status::Ok();
  return store.QueryAudit(filter, [&](const AuditRecord& row) {
    return write(format == AuditFormat::kCsv ? AuditCsvLine(row) : AuditNdjsonLine(row));
  });
}

}  // namespace kenning::ontology
