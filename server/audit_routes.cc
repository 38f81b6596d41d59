// The audit trail for auditors: query (paged JSON or streamed ndjson/csv)
// and chain verification.
#include "ontology/audit_export.h"
#include "ontology/clock.h"
#include "ontology/json_mapping.h"
#include "server/api.h"
#include "server/json_body.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

constexpr int64_t kDefaultLimit = 100;
constexpr int64_t kMaxLimit = 1000;
// Rows read per store query while streaming: bounds memory and keeps no
// read snapshot open while a slow client drains the stream.
constexpr int64_t kStreamPage = 500;

// A time bound normalised to the stored form, so string comparison in the
// store is time comparison.
std::string TimeBound(const HttpRequest& request, const char* key) {
  auto text = request.Query(key);
  if (!text || text->empty()) return "";
  auto ms = ontology::ParseUtcMillis(*text);
  if (!ms.ok()) {
    throw Problem(400, "invalid-input",
                  std::string("query parameter '") + key +
                      "' must be a UTC time such as 2026-01-31 or 2026-01-31T12:00:00Z",
                  key);
  }
  return ontology::FormatUtcMillis(*ms);
}

ontology::AuditFilter Filter(const HttpRequest& request) {
  ontology::AuditFilter f;
  f.since = TimeBound(request, "since");
  f.until = TimeBound(request, "until");
  f.actor = request.Query("actor").value_or("");
  f.action = request.Query("action").value_or("");
  f.entity = request.Query("entity").value_or("");
  f.entity_id = request.Query("entity_id").value_or("");
  f.after_seq = QueryInt(request, "after_seq", 0, 0, INT64_MAX);
  return f;
}

std::vector<ontology::AuditRecord> Page(ontology::Store& store, ontology::AuditFilter filter,
                                        int64_t limit) {
  filter.limit = limit;
  std::vector<ontology::AuditRecord> rows;
  Check(store.QueryAudit(filter, [&](const ontology::AuditRecord& r) {
    rows.push_back(r);
    return true;
  }));
  return rows;
}

HttpResponse JsonPage(ontology::Store& store, const ontology::AuditFilter& filter, int64_t limit) {
  // One row more than asked says whether there is a next page.
  std::vector<ontology::AuditRecord> rows = Page(store, filter, limit + 1);
  const bool more = static_cast<int64_t>(rows.size()) > limit;
  if (more) rows.pop_back();
  json out = json::array();
  for (const auto& r : rows) out.push_back(ontology::AuditJson(r));
  return JsonResponse({{"rows", out}, {"next_after_seq", more ? json(rows.back().seq) : json()}});
}

HttpResponse Export(ontology::Store& store, ontology::AuditFilter filter,
                    ontology::AuditFormat format) {
  const bool csv = format == ontology::AuditFormat::kCsv;
  HttpResponse r;
  r.content_type = csv ? "text/csv; charset=utf-8" : "application/x-ndjson";
  r.headers["Content-Disposition"] =
      std::string("attachment; filename=\"kenning-audit.") + (csv ? "csv" : "ndjson") + "\"";
  r.stream = [&store, filter, csv](StreamSink& sink) mutable {
    if (csv && !sink.Write(ontology::AuditCsvHeader())) return;
    while (true) {
      std::vector<ontology::AuditRecord> rows;
      try {
        rows = Page(store, filter, kStreamPage);
      } catch (const Problem& p) {
        // The status line is gone: an ndjson reader sees an error line.
        if (!csv) (void)sink.Write(ontology::DumpJson({{"error", p.detail}}) + "\n");
        return;
      }
      for (const auto& row : rows) {
        if (!sink.Write(csv ? ontology::AuditCsvLine(row) : ontology::AuditNdjsonLine(row))) return;
      }
      if (static_cast<int64_t>(rows.size()) < kStreamPage) return;
      filter.after_seq = rows.back().seq;
    }
  };
  return r;
}

}  // namespace

std::vector<Route> AuditRoutes(ApiState& state) {
  ontology::Store& store = *state.deps.store;
  return {
      {"GET", "/v1/audit", kAuditor,
       [&store](RequestContext& ctx) {
         ontology::AuditFilter filter = Filter(ctx.http);
         const std::string format = ctx.http.Query("format").value_or("json");
         if (format == "json") {
           return JsonPage(store, filter, QueryInt(ctx.http, "limit", kDefaultLimit, 1, kMaxLimit));
         }
         auto parsed = ontology::ParseAuditFormat(format);
         if (!parsed.ok()) {
           throw Problem(400, "invalid-input",
                         "query parameter 'format' must be json, ndjson or csv", "format");
         }
         return Export(store, filter, *parsed);
       }},
      {"GET", "/v1/audit/verify", kAuditor,
       [&store](RequestContext&) {
         auto v = store.VerifyAudit();
         Check(v.status());
         return JsonResponse({{"ok", v->ok},
                              {"rows", v->rows},
                              {"first_bad", v->first_bad ? json(*v->first_bad) : json()},
                              {"message", v->message}});
       }},
  };
}

}  // namespace kenning::server
