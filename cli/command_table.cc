#include "cli/command_table.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace kenning::cli {

const std::vector<CommandInfo>& Commands() {
  static const std::vector<CommandInfo> table = {
      {10, "serve", "Serve the REST API and the expert page", true},
      {15, "demo", "Replay a robot drive against kenning, playing the human expert", true},
      {20, "replay",
       "Send a recording (video or image folder) to kenning frame by frame; CSV, JSON, SVG", true},
      {30, "references", "Build, import and inspect reference sets", true},
      {35, "embed", "Embed image files (JPEG/PNG) with a visual embedder", true},
      {40, "calibrate",
       "Solve the kernel width S* of a reference set: mean exp(-d(E)^2/S*^2) = 0.5", true},
      {45, "vectors", "word vectors: import, info, neighbors", false},
      {58, "assess", "Assess one image or embedding (.npy, JSON array) against the store", true},
      {60, "eval", "Measure CA-zero, CA-expert and route replay for each method, side by side",
       true},
      {61, "eval-statements",
       "Measure what competence statements do on a fresh store, with and without the default "
       "knowledge graph, and fit the word-similarity calibration",
       true},
      {80, "knowledge", "Export, import and seed concepts, relations, statements", false},
      {85, "token", "Create, list and revoke API tokens", false},
      {90, "audit", "Verify and export the audit trail", false},
      {95, "report", "An auditor's report of one robot over a period: one self-contained HTML file",
       true},
  };
  return table;
}

const CommandInfo& Command(std::string_view name) {
  for (const CommandInfo& c : Commands()) {
    if (name == c.name) return c;
  }
  std::fprintf(stderr, "kenning: command '%s' is not in cli/command_table.cc\n",
               std::string(name).c_str());
  std::abort();
}

CLI::App* AddCommand(CLI::App& root, std::string_view name) {
  const CommandInfo& c = Command(name);
  return root.add_subcommand(c.name, c.description);
}

}  // namespace kenning::cli
