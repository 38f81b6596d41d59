// `kenning report --data DIR --robot R [--since T] [--until T] -o FILE`: an
// auditor's report of one robot over a period as one self-contained HTML file
// (cli/report_html.h), read from the store's audit trail.

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "cli/report_html.h"
#include "ontology/clock.h"
#include "ontology/sqlite_store.h"

namespace kenning::cli {
namespace {

struct ReportOptions {
  std::string data, robot, since, until, output;
};

// The rows `filter` selects that succeeded and `keep` accepts, in seq order.
std::vector<ontology::AuditRecord> Rows(
    ontology::Store& store, const ontology::AuditFilter& filter,
    const std::function<bool(const ontology::AuditRecord&)>& keep) {
  std::vector<ontology::AuditRecord> rows;
  Status status = store.QueryAudit(filter, [&](const ontology::AuditRecord& r) {
    if (r.outcome == "ok" && keep(r)) rows.push_back(r);
    return true;
  });
  if (!status.ok()) Fail(status);
  return rows;
}

void Run(const ReportOptions& o) {
  auto opened = ontology::SqliteStore::OpenExistingDataDir(o.data);
  if (!opened.ok()) Fail(opened.status());
  ontology::Store& store = **opened;
  ReportInput in;
  in.robot = o.robot;
  in.since = UtcTimeOption(o.since, "--since");
  in.until = UtcTimeOption(o.until, "--until");
  in.generated_at = ontology::FormatUtcMillis(ontology::NowUnixMillis());
  in.store = o.data;
  ontology::AuditFilter period;
  period.since = in.since;
  period.until = in.until;

  // The robot's rows, merged in seq order: its assessments, and its prompts'
  // rows (which name the robot in their details).
  ontology::AuditFilter assess = period;
  assess.action = "assess";
  assess.entity = "robot";
  assess.entity_id = o.robot;
  in.rows = Rows(store, assess, [](const ontology::AuditRecord&) { return true; });
  if (in.rows.empty()) {
    Fail(NotFoundError("the audit trail has no assessment of robot '" + o.robot +
                       "' in the period; check --robot, --since and --until"));
  }
  ontology::AuditFilter prompt = period;
  prompt.action = "prompt.";
  for (ontology::AuditRecord& r : Rows(store, prompt, [&](const ontology::AuditRecord& r) {
         const auto d = nlohmann::json::parse(r.details_json, nullptr, false);
         return d.is_object() && d.value("robot", std::string()) == o.robot;
       })) {
    in.rows.push_back(std::move(r));
  }
  std::sort(
      in.rows.begin(), in.rows.end(),
      [](const ontology::AuditRecord& a, const ontology::AuditRecord& b) { return a.seq < b.seq; });
  for (const char* prefix : {"statement.", "relation.", "concept.", "skill.", "knowledge."}) {
    ontology::AuditFilter change = period;
    change.action = prefix;
    for (ontology::AuditRecord& r :
         Rows(store, change, [](const ontology::AuditRecord&) { return true; })) {
      in.changes.push_back(std::move(r));
    }
  }
  std::sort(
      in.changes.begin(), in.changes.end(),
      [](const ontology::AuditRecord& a, const ontology::AuditRecord& b) { return a.seq < b.seq; });
  auto chain = store.VerifyAudit();
  if (!chain.ok()) Fail(chain.status());
  in.chain = *chain;

  std::ofstream out(o.output, std::ios::binary);
  out << ReportHtml(in);
  out.close();
  if (!out) Fail(InternalError("cannot write " + o.output));
  std::fprintf(stderr, "kenning: wrote %s (%zu rows of robot %s)\n", o.output.c_str(),
               in.rows.size(), o.robot.c_str());
  if (!in.chain.ok) {
    Fail(DataLossError("the audit trail was tampered with or damaged: " + in.chain.message +
                       "; the report says so"));
  }
}

const CommandRegistration kReport(Command("report").order, [](CLI::App& root) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = AddCommand(root, "report");
  cmd->add_option("--data", o->data, "Data folder holding kenning.db")->required();
  cmd->add_option("--robot", o->robot, "The robot reported on")->required();
  cmd->add_option("--since", o->since, "From this UTC time (YYYY-MM-DD[THH:MM:SSZ])");
  cmd->add_option("--until", o->until, "Before this UTC time");
  cmd->add_option("--output,-o", o->output, "The HTML file to write")->required();
  cmd->callback([o] { Run(*o); });
});

}  // namespace
}  // namespace kenning::cli
