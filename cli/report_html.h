#ifndef KENNING_CLI_REPORT_HTML_H_
#define KENNING_CLI_REPORT_HTML_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ontology/audit_record.h"

namespace kenning::cli {

//! What an auditor's report is about.
struct ReportHeader {
  std::string robot;
  std::string since, until;  //!< the period as asked ("" open)
  std::string generated_at;
  std::string store;  //!< the data folder, as named
};

//! An auditor's report of one robot over a period (`kenning report`), built
//! row by row as the audit trail streams past: it keeps each session's
//! counts and a timeline of at most a few thousand points, the prompts, runs
//! of request_assistance and the versions in force, never the rows
//! themselves, so a long period costs memory for its figures only.
class Report {
 public:
  explicit Report(ReportHeader header);
  ~Report();
  Report(const Report&) = delete;
  Report& operator=(const Report&) = delete;

  //! One "assess" row of the robot (reasoning/assessment_record.h), in seq order.
  void AddAssessment(const ontology::AuditRecord& row);
  //! A "prompt.create", "prompt.answer" or "prompt.retract" row of the robot.
  void AddPromptEvent(const ontology::AuditRecord& row);
  //! A knowledge or settings change in the period (statement.*, skill.settings, ...).
  void AddChange(const ontology::AuditRecord& row);
  //! The whole chain, walked when the report was made.
  void SetChain(const ontology::AuditVerification& chain);

  int64_t assessments() const;

  //! The report as one self-contained HTML document (inline CSS and SVG, no
  //! script, no external resource): the chain's verification, the versions
  //! in force, each session's timeline, every prompt with its answers and
  //! retractions, every request_assistance (consecutive frames of a session
  //! stopped for the same reason as one row, with their count), and the
  //! knowledge and settings changes. Every text from the store is escaped.
  std::string Html() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace kenning::cli

#endif  // KENNING_CLI_REPORT_HTML_H_
