// `kenning serve`: the REST API and the expert page.

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <thread>

#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "cli/host_defaults.h"
#include "server/host.h"

namespace kenning::cli {
namespace {

struct ServeArgs {
  server::HostOptions host = BuiltHostOptions();
  std::string listen = "127.0.0.1:8080";
};

Status ParseListen(const std::string& text, server::HostOptions* o) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    return InvalidArgumentError("--listen must be HOST:PORT (e.g. 127.0.0.1:8080), not '" + text +
                                "'");
  }
  const std::string port = text.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 ||
      std::stoi(port) > 65535) {
    return InvalidArgumentError("--listen port must be a number from 0 to 65535, not '" + port +
                                "'");
  }
  o->host = text.substr(0, colon);
  if (o->host.size() > 2 && o->host.front() == '[' && o->host.back() == ']') {
    o->host = o->host.substr(1, o->host.size() - 2);
  }
  o->port = std::stoi(port);
  return Status::Ok();
}

// SIGINT/SIGTERM write their number to a pipe (async-signal-safe, whichever
// thread the kernel picks); one waiting thread reads it and stops the server
// gracefully, outside any signal handler.
int g_signal_pipe[2] = {-1, -1};

void OnSignal(int sig) {
  const char c = static_cast<char>(sig);
  [[maybe_unused]] ssize_t n = write(g_signal_pipe[1], &c, 1);
}

void Run(ServeArgs& args) {
  Status listen = ParseListen(args.listen, &args.host);
  if (!listen.ok()) Fail(listen);
  if (pipe(g_signal_pipe) != 0) Fail(InternalError("cannot create the signal pipe"));
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  signal(SIGPIPE, SIG_IGN);

  auto host = server::Host::Start(args.host);
  if (!host.ok()) Fail(host.status());
  const std::string url = "http://" + args.host.host + ":" + std::to_string((*host)->port()) + "/";
  if (!(*host)->first_admin_token().empty()) {
    std::fprintf(stderr,
                 "kenning: first start: an admin token was created; it is shown only once:\n"
                 "\n    %s\n\n"
                 "kenning: paste it on the page to sign in, or send it as "
                 "'Authorization: Bearer <token>'\n",
                 (*host)->first_admin_token().c_str());
  }
  std::fprintf(stderr, "kenning: listening on %s (the page: %s, the API: %sv1/openapi.yaml)\n",
               url.c_str(), url.c_str(), url.c_str());
  std::fflush(stderr);
  server::Host* h = host->get();
  std::thread waiter([h] {
    char sig = 0;
    if (read(g_signal_pipe[0], &sig, 1) != 1 || sig == 0) return;  // 0: Run ended by itself
    std::fprintf(stderr, "kenning: %s: finishing requests in flight, then stopping\n",
                 sig == SIGINT ? "SIGINT" : "SIGTERM");
    h->Stop();
  });
  Status served = h->Run();
  const char done = 0;
  [[maybe_unused]] ssize_t n = write(g_signal_pipe[1], &done, 1);
  waiter.join();
  host->reset();
  if (!served.ok()) Fail(served);
  std::fprintf(stderr, "kenning: stopped\n");
}

const CommandRegistration kServe(Command("serve").order, [](CLI::App& root) {
  auto args = std::make_shared<ServeArgs>();
  server::HostOptions& o = args->host;
  CLI::App* cmd = AddCommand(root, "serve");
  cmd->set_config("--config", "",
                  "A TOML/INI file with any of these options (e.g. listen = \"...\")");
  cmd->add_option("--listen", args->listen, "HOST:PORT to listen on")
      ->envname("KENNING_LISTEN")
      ->capture_default_str();
  CLI::Option* data = cmd->add_option("--data", o.data_dir, "Folder of the store and all state")
                          ->envname("KENNING_DATA")
                          ->capture_default_str();
  AddStoreOption(cmd, &o.store_uri, data)->envname("KENNING_STORE");
  cmd->add_option("--vectors", o.vectors, "Word-vector file (.kvec, GloVe, word2vec, wink JSON)")
      ->envname("KENNING_VECTORS")
      ->capture_default_str();
  cmd->add_option("--embedder", o.embedder, "mobilenetv2, gist, or an ONNX configuration file")
      ->envname("KENNING_EMBEDDER")
      ->capture_default_str();
  cmd->add_option("--references", o.references,
                  "Image folder (a subfolder per environment) or reference file; default: the "
                  "store's set, else the shared scene15 train split")
      ->envname("KENNING_REFERENCES");
  cmd->add_option("--method", o.method,
                  "default or paper, or a variant as kenning eval names it (e.g. "
                  "default/calibrated=0/weight=1, the default before its calibration)")
      ->envname("KENNING_METHOD")
      ->capture_default_str();
  cmd->add_option("--web", o.web_dir, "Folder of the page's static files (empty: no page)")
      ->envname("KENNING_WEB")
      ->capture_default_str();
  cmd->add_option("--threads", o.http.threads, "Connection threads (one per open connection)")
      ->envname("KENNING_THREADS")
      ->capture_default_str();
  cmd->add_option("--assess-slots", o.api.assess_slots,
                  "Frames assessed at once, the others queued in arrival order (0: no limit, "
                  "-1: the cores + 1)")
      ->envname("KENNING_ASSESS_SLOTS")
      ->check(CLI::Range(-1, 1 << 16))
      ->capture_default_str();
  cmd->add_option("--max-waits-per-token", o.api.max_waits_per_token,
                  "Prompt long-polls and event streams one token may hold at once")
      ->envname("KENNING_MAX_WAITS_PER_TOKEN")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-waits", o.api.max_waits,
                  "Long-polls and event streams held at once in all (0: three quarters of "
                  "--threads)")
      ->envname("KENNING_MAX_WAITS")
      ->capture_default_str();
  cmd->add_option("--max-body", o.http.max_body_bytes, "Largest request body, bytes")
      ->envname("KENNING_MAX_BODY")
      ->capture_default_str();
  cmd->add_option("--max-image", o.api.max_image_bytes, "Largest encoded image, bytes")
      ->envname("KENNING_MAX_IMAGE")
      ->capture_default_str();
  cmd->add_option("--max-pixels", o.api.max_image_pixels, "Largest decoded image, pixels")
      ->envname("KENNING_MAX_PIXELS")
      ->capture_default_str();
  cmd->add_option("--max-dim", o.api.max_embedding_dim, "Longest accepted embedding")
      ->envname("KENNING_MAX_DIM")
      ->capture_default_str();
  cmd->add_option("--max-sessions", o.max_sessions,
                  "Robot sessions whose last known frame is kept for propagation")
      ->envname("KENNING_MAX_SESSIONS")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--read-timeout", o.http.read_timeout_s, "Seconds a client may take per read")
      ->envname("KENNING_READ_TIMEOUT")
      ->capture_default_str();
  cmd->add_option("--max-headers", o.http.max_headers, "Most header fields in a request")
      ->envname("KENNING_MAX_HEADERS")
      ->capture_default_str();
  cmd->add_option("--trusted-proxy", o.http.trusted_proxies,
                  "Address of a reverse proxy whose X-Forwarded-For names the client "
                  "(repeatable; see docs/deploy/)")
      ->envname("KENNING_TRUSTED_PROXY")
      ->delimiter(',');
  cmd->callback([args] { Run(*args); });
});

}  // namespace
}  // namespace kenning::cli
