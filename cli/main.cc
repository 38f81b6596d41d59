// The `kenning` command: subcommands are registered by the files of cli/.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "cli/command_registry.h"
#include "cli/command_table.h"

int main(int argc, char** argv) {
  if (int status = kenning::cli::HandOverFullCommand(argc, argv); status >= 0) return status;
  CLI::App app{"kenning: competence self-assessment for robots", "kenning"};
  app.set_version_flag("--version", std::string("kenning ") + KENNING_VERSION);
  app.require_subcommand(1);
  for (const auto& setup : kenning::cli::RegisteredCommands()) setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // the command already printed its one-line error
  } catch (const CLI::ParseError& e) {
    // One line: what was wrong and where to look.
    std::string where = "kenning";
    for (const CLI::App* sub = &app; sub != nullptr;) {
      auto subs = sub->get_subcommands();
      if (subs.empty()) break;
      sub = subs.front();
      where += " " + sub->get_name();
    }
    std::fprintf(stderr, "kenning: %s (see '%s --help')\n", e.what(), where.c_str());
    return 2;
  }
  return 0;
}
