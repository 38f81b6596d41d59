#include "cli/command_registry.h"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "ontology/clock.h"

namespace kenning::cli {
namespace {

struct Entry {
  int order;
  CommandSetup setup;
};

std::vector<Entry>& Registry() {
  static std::vector<Entry> entries;
  return entries;
}

}  // namespace

CommandRegistration::CommandRegistration(int order, CommandSetup setup) {
  Registry().push_back({order, std::move(setup)});
}

std::vector<CommandSetup> RegisteredCommands() {
  std::vector<Entry> sorted = Registry();
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Entry& a, const Entry& b) { return a.order < b.order; });
  std::vector<CommandSetup> out;
  for (auto& e : sorted) out.push_back(std::move(e.setup));
  return out;
}

int ExitCode(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return 0;
    case StatusCode::kInvalidArgument: return 2;
    case StatusCode::kNotFound: return 3;
    case StatusCode::kDataLoss: return 4;
    default: return 1;
  }
}

void Fail(const Status& status) {
  // One line, whatever a library put in the message (OpenCV's span several).
  std::string line = status.message();
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (!status.ok()) std::fprintf(stderr, "kenning: %s\n", line.c_str());
  throw CLI::RuntimeError(ExitCode(status.code()));
}

std::string UtcTimeOption(const std::string& text, const char* option) {
  if (text.empty()) return text;
  auto ms = ontology::ParseUtcMillis(text);
  if (!ms.ok()) Fail(ms.status().WithContext(option));
  return ontology::FormatUtcMillis(*ms);
}

CLI::Option* AddStoreOption(CLI::App* cmd, std::string* uri, CLI::Option* data) {
  return cmd
      ->add_option("--store", *uri,
                   "PostgreSQL database of the store (postgresql://user@host/database), "
                   "instead of --data")
      ->excludes(data);
}

}  // namespace kenning::cli
