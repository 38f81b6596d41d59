#ifndef KENNING_CLI_REPORT_HTML_H_
#define KENNING_CLI_REPORT_HTML_H_

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ontology/audit_record.h"

namespace kenning::cli {

//! What an auditor's report covers, read from the store's audit trail
//! (`kenning report`): one robot over a period.
struct ReportInput {
  std::string robot;
  std::string since, until;  //!< the period as asked ("" open)
  std::string generated_at;
  std::string store;  //!< the data folder, as named
  //! The robot's rows in the period, in seq order: its assessments
  //! ("assess") and what happened to its prompts ("prompt.create",
  //! "prompt.answer", "prompt.retract"), only those that succeeded.
  std::vector<ontology::AuditRecord> rows;
  //! Changes of knowledge and settings in the period (statement.*,
  //! relation.*, concept.*, skill.settings, knowledge.*), which set the
  //! versions in force.
  std::vector<ontology::AuditRecord> changes;
  ontology::AuditVerification chain;  //!< the whole chain, walked when the report was made
};

//! The report as one self-contained HTML document (inline CSS and SVG, no
//! script, no external resource): the chain's verification, the versions in
//! force, each session's timeline, every ask and its answer (and any
//! retraction), every request_assistance with its explanation, and the
//! knowledge and settings changes. Every text from the store is escaped.
std::string ReportHtml(const ReportInput& in);

}  // namespace kenning::cli

#endif  // KENNING_CLI_REPORT_HTML_H_
