// `kenning` itself: the commands that need only the SQLite store and
// word-vector files run here; the full ones (cli/command_table.cc), and any
// command given a PostgreSQL --store, are handed to kenning-full beside this
// executable, so loading OpenCV, OpenBLAS, libpq and the HTTP service is
// paid only by the commands that use them.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "cli/command_registry.h"
#include "cli/command_table.h"

namespace kenning::cli {
namespace {

std::filesystem::path FullExecutable() {
  std::error_code ec;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "kenning-full";  // found on PATH by execvp
  return self.parent_path() / "kenning-full";
}

// The full commands in `kenning --help`, with their descriptions; they are
// never parsed here (HandOverFullCommand runs first).
const bool kListed = [] {
  for (const CommandInfo& c : Commands()) {
    if (!c.full) continue;
    CommandRegistration(c.order,
                        [&c](CLI::App& root) { root.add_subcommand(c.name, c.description); });
  }
  return true;
}();

}  // namespace

int HandOverFullCommand(int argc, char** argv) {
  if (argc < 2) return -1;
  const std::string_view first = argv[1];
  bool full = false;
  for (const CommandInfo& c : Commands()) full = full || (c.full && first == c.name);
  // A PostgreSQL store is opened by kenning-full: this program has no libpq.
  for (int i = 2; i < argc && !full; ++i) {
    const std::string_view arg = argv[i];
    full = arg == "--store" || arg.starts_with("--store=");
  }
  if (!full) return -1;
  const std::filesystem::path path = FullExecutable();
  execvp(path.c_str(), argv);
  std::fprintf(stderr, "kenning: cannot start %s for '%s': %s (build it: scripts/setup)\n",
               path.c_str(), argv[1], std::strerror(errno));
  return 1;
}

}  // namespace kenning::cli
