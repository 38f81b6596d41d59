#ifndef KENNING_TESTS_KENNING_BINARY_H_
#define KENNING_TESTS_KENNING_BINARY_H_

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace kenning::testing {

//! The `kenning` executable of this build (KENNING_BINARY_DIR/kenning).
inline std::filesystem::path KenningBinary() {
  return std::filesystem::path(KENNING_BINARY_DIR) / "kenning";
}

struct KenningResult {
  int exit_code = -1;
  std::string out;  //!< stdout (and stderr when asked)
};

//! Runs `command` through the shell: its exit code and stdout (redirect
//! stderr in `command` to read it too).
inline KenningResult RunCommand(const std::string& command) {
  KenningResult r;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) r.out.append(buffer, n);
  int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

//! Runs `kenning ARGS` through the shell (stderr discarded, or with
//! `with_stderr` read into `out` after stdout's lines as they come).
inline KenningResult RunKenning(const std::string& args, bool with_stderr = false) {
  return RunCommand(KenningBinary().string() + " " + args +
                    (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

}  // namespace kenning::testing

#endif  // KENNING_TESTS_KENNING_BINARY_H_
