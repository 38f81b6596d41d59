#ifndef KENNING_CLI_COMMAND_REGISTRY_H_
#define KENNING_CLI_COMMAND_REGISTRY_H_

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "base/status.h"

namespace kenning::cli {

//! Adds one subcommand (with its options and callback) to the root app.
using CommandSetup = std::function<void(CLI::App& root)>;

//! Registers a subcommand at static-initialisation time. cli/ files are linked
//! into the executable directly (not through an archive), so every file's
//! registration runs. `order` fixes the position in `kenning --help`.
struct CommandRegistration {
  CommandRegistration(int order, CommandSetup setup);
};

//! All registrations, sorted by order.
std::vector<CommandSetup> RegisteredCommands();

//! Ends the running command with `status`: prints "kenning: <message>" on one
//! line to stderr and exits with the code's exit status (ok → 0). Used by
//! subcommand callbacks; throws CLI::RuntimeError to unwind cleanly.
[[noreturn]] void Fail(const Status& status);

//! A time option ("2024-05-01" or "2024-05-01T12:00:00Z") as the audit
//! trail writes times ("2024-05-01T12:00:00.000Z"); "" stays "". Ends the
//! command with an error naming `option` when the text is not a time.
std::string UtcTimeOption(const std::string& text, const char* option);

//! Adds --store URI to `cmd`: the PostgreSQL database of the store, instead
//! of the SQLite store of `data` (the command's --data option), which it
//! excludes. Open the store with ontology::OpenStoreAt.
CLI::Option* AddStoreOption(CLI::App* cmd, std::string* uri, CLI::Option* data);

//! Process exit status for a code: 0 ok, 2 invalid argument, 3 not found,
//! 4 data loss, 1 anything else.
int ExitCode(StatusCode code);

}  // namespace kenning::cli

#endif  // KENNING_CLI_COMMAND_REGISTRY_H_
