#ifndef KENNING_CLI_EVAL_REPORT_H_
#define KENNING_CLI_EVAL_REPORT_H_

#include <vector>

#include <nlohmann/json.hpp>

#include "reasoning/evaluation_sequences.h"
#include "reasoning/evaluation_splits.h"

namespace kenning::cli {

//! Tables of `kenning eval`'s class-split protocols (outside and inside the
//! references, the trade-off over the continue weight), every method side
//! by side, on stdout.
void PrintSplitTables(const std::vector<reasoning::SplitEvaluation>& results,
                      const reasoning::SplitOptions& options, size_t classes);
void PrintSequenceTables(const std::vector<reasoning::SequenceEvaluation>& results,
                         const reasoning::SequenceOptions& options);

nlohmann::json JsonOf(const reasoning::SplitEvaluation& r);
nlohmann::json JsonOf(const reasoning::SequenceEvaluation& r);

}  // namespace kenning::cli

#endif  // KENNING_CLI_EVAL_REPORT_H_
