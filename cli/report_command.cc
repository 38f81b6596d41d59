// `kenning report --data DIR --robot R [--since T] [--until T] -o FILE`: an
// auditor's report of one robot over a period as one self-contained HTML file
// (cli/report_html.h), read from the store's audit trail.

#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <string>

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

// Streams the rows `filter` selects that succeeded to `sink`.
void Each(ontology::Store& store, const ontology::AuditFilter& filter,
          const std::function<void(const ontology::AuditRecord&)>& sink) {
  Status status = store.QueryAudit(filter, [&](const ontology::AuditRecord& r) {
    if (r.outcome == "ok") sink(r);
    return true;
  });
  if (!status.ok()) Fail(status);
}

void Run(const ReportOptions& o) {
  auto opened = ontology::SqliteStore::OpenExistingDataDir(o.data);
  if (!opened.ok()) Fail(opened.status());
  ontology::Store& store = **opened;
  ReportHeader header;
  header.robot = o.robot;
  header.since = UtcTimeOption(o.since, "--since");
  header.until = UtcTimeOption(o.until, "--until");
  header.generated_at = ontology::FormatUtcMillis(ontology::NowUnixMillis());
  header.store = o.data;
  ontology::AuditFilter period;
  period.since = header.since;
  period.until = header.until;
  Report report(header);

  ontology::AuditFilter assess = period;  // the robot's assessments
  assess.action = "assess";
  assess.entity = "robot";
  assess.entity_id = o.robot;
  Each(store, assess, [&](const ontology::AuditRecord& r) { report.AddAssessment(r); });
  if (report.assessments() == 0) {
    Fail(NotFoundError("the audit trail has no assessment of robot '" + o.robot +
                       "' in the period; check --robot, --since and --until"));
  }
  ontology::AuditFilter prompt = period;  // its prompts' rows name the robot in their details
  prompt.action = "prompt.";
  Each(store, prompt, [&](const ontology::AuditRecord& r) {
    const auto d = nlohmann::json::parse(r.details_json, nullptr, false);
    if (d.is_object() && d.value("robot", std::string()) == o.robot) report.AddPromptEvent(r);
  });
  for (const char* prefix : {"statement.", "relation.", "concept.", "skill.", "knowledge."}) {
    ontology::AuditFilter change = period;
    change.action = prefix;
    Each(store, change, [&](const ontology::AuditRecord& r) { report.AddChange(r); });
  }
  auto chain = store.VerifyAudit();
  if (!chain.ok()) Fail(chain.status());
  report.SetChain(*chain);

  std::ofstream out(o.output, std::ios::binary);
  out << report.Html();
  out.close();
  if (!out) Fail(InternalError("cannot write " + o.output));
  std::fprintf(stderr, "kenning: wrote %s (%lld assessments of robot %s)\n", o.output.c_str(),
               static_cast<long long>(report.assessments()), o.robot.c_str());
  if (!chain->ok) {
    Fail(DataLossError("the audit trail was tampered with or damaged: " + chain->message +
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
