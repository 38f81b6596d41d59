#ifndef KENNING_CLI_COMMAND_TABLE_H_
#define KENNING_CLI_COMMAND_TABLE_H_

#include <CLI/CLI.hpp>

#include <string_view>
#include <vector>

namespace kenning::cli {

//! One top-level subcommand of `kenning`.
struct CommandInfo {
  int order;                //!< position in `kenning --help`
  const char* name;         //!< "serve"
  const char* description;  //!< the line `kenning --help` shows
  //! Needs images, the word space or BLAS (OpenCV, OpenBLAS, the HTTP
  //! service): it lives in kenning-full, which `kenning` hands the whole
  //! command line to. The others run in `kenning` itself, which links only
  //! the store and the word-vector files, so they start in milliseconds.
  bool full;
};

//! Every top-level subcommand, in help order: the one list both executables
//! read, so `kenning --help` names the full commands without linking them.
const std::vector<CommandInfo>& Commands();

//! The entry for `name`; the program aborts when there is none (a
//! command file naming a command the table lacks is a build mistake).
const CommandInfo& Command(std::string_view name);

//! root.add_subcommand with the table's name and description of `name`.
CLI::App* AddCommand(CLI::App& root, std::string_view name);

//! Called by main before parsing. In `kenning`: when argv[1] names a full
//! command, replaces the process (same pid, same arguments) by kenning-full
//! from the same folder, and returns only when that fails, with the exit
//! status to end with; else returns -1. In kenning-full: returns -1.
int HandOverFullCommand(int argc, char** argv);

}  // namespace kenning::cli

#endif  // KENNING_CLI_COMMAND_TABLE_H_
