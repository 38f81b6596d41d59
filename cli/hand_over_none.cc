// kenning-full runs every command itself.
#include "cli/command_table.h"

namespace kenning::cli {

int HandOverFullCommand(int /*argc*/, char** /*argv*/) { return -1; }

}  // namespace kenning::cli
