// `kenning audit verify|export`: the hash-chained audit trail of --data DIR
// (or --store URI).

#include <cstdio>
#include <memory>
#include <string>

#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "ontology/audit_export.h"
#include "ontology/store_location.h"

namespace kenning::cli {
namespace {

struct AuditOptions {
  std::string data;
  std::string store;
  std::string format = "ndjson";
  std::string since;
  std::string until;
  std::string actor;
  std::string action;
  std::string entity;
  std::string output;
};

void RunVerify(const AuditOptions& o) {
  auto store = ontology::OpenStoreAt({o.data, o.store}, ontology::StoreAccess::kExisting);
  if (!store.ok()) Fail(store.status());
  auto result = (*store)->VerifyAudit();
  if (!result.ok()) Fail(result.status());
  if (result->ok) {
    std::printf("ok: %lld rows, hash chain intact\n", static_cast<long long>(result->rows));
    return;
  }
  std::printf("FAILED: %s (first bad row %lld of %lld)\n", result->message.c_str(),
              static_cast<long long>(result->first_bad.value_or(0)),
              static_cast<long long>(result->rows));
  Fail(DataLossError("the audit trail was tampered with or damaged: " + result->message));
}

void RunExport(const AuditOptions& o) {
  auto format = ontology::ParseAuditFormat(o.format);
  if (!format.ok()) Fail(format.status());
  ontology::AuditFilter filter;
  filter.since = UtcTimeOption(o.since, "--since");
  filter.until = UtcTimeOption(o.until, "--until");
  filter.actor = o.actor;
  filter.action = o.action;
  filter.entity = o.entity;
  auto store = ontology::OpenStoreAt({o.data, o.store}, ontology::StoreAccess::kExisting);
  if (!store.ok()) Fail(store.status());
  std::FILE* out = stdout;
  if (!o.output.empty() && o.output != "-") {
    out = std::fopen(o.output.c_str(), "wb");
    if (out == nullptr) Fail(FailedPreconditionError("cannot write '" + o.output + "'"));
  }
  bool write_failed = false;
  Status status = ontology::ExportAudit(**store, filter, *format, [&](std::string_view line) {
    write_failed = std::fwrite(line.data(), 1, line.size(), out) != line.size();
    return !write_failed;
  });
  if (out != stdout && std::fclose(out) != 0) write_failed = true;
  if (!status.ok()) Fail(status);
  if (write_failed) Fail(InternalError("writing the export failed (disk full or pipe closed?)"));
}

static CommandRegistration reg(Command("audit").order, [](CLI::App& root) {
  auto o = std::make_shared<AuditOptions>();
  auto* audit = AddCommand(root, "audit");
  audit->require_subcommand(1);

  auto* verify = audit->add_subcommand("verify", "Walk the hash chain; exit 4 if it is broken");
  AddStoreOption(verify, &o->store,
                 verify->add_option("--data", o->data, "Data folder holding kenning.db"));
  verify->callback([o] { RunVerify(*o); });

  auto* exp = audit->add_subcommand("export", "Stream audit rows as NDJSON or CSV");
  AddStoreOption(exp, &o->store,
                 exp->add_option("--data", o->data, "Data folder holding kenning.db"));
  exp->add_option("--format", o->format, "ndjson (default) or csv");
  exp->add_option("--since", o->since, "Rows at or after this UTC time (YYYY-MM-DD[THH:MM:SSZ])");
  exp->add_option("--until", o->until, "Rows before this UTC time");
  exp->add_option("--actor", o->actor, "Only rows by this actor");
  exp->add_option("--action", o->action, "Only this action, or a prefix ending in '.'");
  exp->add_option("--entity", o->entity, "Only rows about this entity type");
  exp->add_option("--output,-o", o->output, "Write to this file instead of stdout");
  exp->callback([o] { RunExport(*o); });
});

}  // namespace
}  // namespace kenning::cli
