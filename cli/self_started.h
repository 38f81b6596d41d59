#ifndef KENNING_CLI_SELF_STARTED_H_
#define KENNING_CLI_SELF_STARTED_H_

#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "base/status.h"
#include "server/host.h"

namespace kenning::cli {

//! A kenning served from a thread of this process while a command replays
//! frames against it (`kenning demo --self-start`, `kenning replay
//! --self-start`), on a free local port, with a temporary store unless the
//! options name a data folder.
class SelfStarted {
 public:
  ~SelfStarted();

  //! Starts the host with `host` (host and port are overridden) and creates
  //! a robot token named `robot` and an expert token. `data_given`: keep
  //! host.data_dir; else a temporary folder removed at the end.
  Status Start(server::HostOptions host, bool data_given, const std::string& robot);

  const std::string& url() const { return url_; }
  const std::string& robot_token() const { return robot_token_; }
  const std::string& expert_token() const { return expert_token_; }
  const std::filesystem::path& data_dir() const { return data_dir_; }

 private:
  std::unique_ptr<server::Host> host_;
  std::thread thread_;
  std::filesystem::path temp_dir_, data_dir_;
  std::string url_, robot_token_, expert_token_;
};

//! The options of a command that can start its own kenning: --self-start,
//! --data (sets *data_given), --references, --vectors, --embedder, --method,
//! written into `host`. The pointers must outlive the command (its args).
void AddSelfStartOptions(CLI::App* cmd, server::HostOptions* host, bool* self_start,
                         bool* data_given);

}  // namespace kenning::cli

#endif  // KENNING_CLI_SELF_STARTED_H_
