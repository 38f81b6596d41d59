#include "tests/server/serve_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fstream>
#include <iterator>
#include <thread>

#include "tests/kenning_binary.h"
#include "tests/server/http_client.h"

extern char** environ;

namespace kenning::testing {

ServeProcess::~ServeProcess() {
  if (pid_ > 0) Kill();
}

bool ServeProcess::Start(const std::vector<std::string>& args, const std::filesystem::path& log,
                         std::chrono::seconds timeout) {
  log_ = log;
  exit_code_ = -1;
  std::vector<std::string> argv = {KenningBinary().string(), "serve", "--listen", "127.0.0.1:0"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (std::string& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const auto start = std::chrono::steady_clock::now();
  int rc = posix_spawn(&pid_, raw[0], &files, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0) {
    pid_ = -1;
    return false;
  }
  // The banner names the port: "kenning: listening on http://127.0.0.1:PORT/ ...".
  const std::string banner = "listening on http://127.0.0.1:";
  while (std::chrono::steady_clock::now() - start < timeout) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      if (WIFEXITED(status)) exit_code_ = WEXITSTATUS(status);
      return false;
    }
    if (port_ == 0) {
      const std::string text = Log();
      const size_t at = text.find(banner);
      if (at != std::string::npos && text.find('/', at + banner.size()) != std::string::npos) {
        port_ = std::stoi(text.substr(at + banner.size()));
      }
    }
    if (port_ != 0 && HttpClient(port_).Request("GET", "/readyz", "", {}, 2000).status == 200) {
      startup_ = std::chrono::steady_clock::now() - start;
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(port_ == 0 ? 5 : 2));
  }
  return false;
}

int ServeProcess::Reap() {
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  port_ = 0;
  return status;
}

bool ServeProcess::Kill() {
  if (pid_ <= 0 || kill(pid_, SIGKILL) != 0) return false;
  const int status = Reap();
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

int ServeProcess::Terminate() {
  if (pid_ <= 0 || kill(pid_, SIGTERM) != 0) return -1;
  const int status = Reap();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ServeProcess::Log() const {
  std::ifstream in(log_);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace kenning::testing
