#ifndef KENNING_TESTS_SERVER_SERVE_PROCESS_H_
#define KENNING_TESTS_SERVER_SERVE_PROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace kenning::testing {

//! The built `kenning serve` (tests/kenning_binary.h) as a child process on
//! a free port, its stderr in a log file. Not thread-safe.
class ServeProcess {
 public:
  ServeProcess() = default;
  ~ServeProcess();  //!< SIGKILLs a child still running
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  //! Starts `kenning serve --listen 127.0.0.1:0 ARGS...` and waits until
  //! GET /readyz answers 200; false (the log says why) when it exits or
  //! `timeout` passes first (exit_code() then says how it exited, -1: it did
  //! not). startup() is the time from spawn to ready.
  bool Start(const std::vector<std::string>& args, const std::filesystem::path& log,
             std::chrono::seconds timeout = std::chrono::seconds(60));
  //! SIGKILL, then reaps the child; true when the signal ended it.
  bool Kill();
  //! SIGTERM (a graceful stop), then reaps it; its exit status (-1: signal).
  int Terminate();

  int port() const { return port_; }
  int exit_code() const { return exit_code_; }
  std::chrono::duration<double> startup() const { return startup_; }
  std::string Log() const;

 private:
  int Reap();
  pid_t pid_ = -1;
  int port_ = 0;
  int exit_code_ = -1;
  std::filesystem::path log_;
  std::chrono::duration<double> startup_{0};
};

}  // namespace kenning::testing

#endif  // KENNING_TESTS_SERVER_SERVE_PROCESS_H_
