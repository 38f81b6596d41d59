#include "cli/self_started.h"

#include <stdlib.h>

#include <cstdio>

#include "ontology/audit_record.h"

namespace kenning::cli {

SelfStarted::~SelfStarted() {
  if (host_ != nullptr) host_->Stop();
  if (thread_.joinable()) thread_.join();
  host_.reset();
  if (!temp_dir_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(temp_dir_, ec);
  }
}

Status SelfStarted::Start(server::HostOptions host, bool data_given, const std::string& robot) {
  if (!data_given) {
    std::string tmpl = (std::filesystem::temp_directory_path() / "kenning-self-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) return InternalError("cannot create a temporary folder");
    temp_dir_ = tmpl;
    host.data_dir = tmpl;
  }
  data_dir_ = host.data_dir;
  host.host = "127.0.0.1";
  host.port = 0;
  host.create_admin_token = false;
  auto started = server::Host::Start(host);
  if (!started.ok()) return started.status();
  host_ = std::move(*started);
  const ontology::Actor actor = ontology::LocalOperator();
  auto r = host_->store().CreateToken(robot, ontology::Role::kRobot, "", actor);
  if (!r.ok()) return r.status();
  auto e = host_->store().CreateToken("self-started-expert", ontology::Role::kExpert, "", actor);
  if (!e.ok()) return e.status();
  robot_token_ = r->plaintext;
  expert_token_ = e->plaintext;
  url_ = "http://127.0.0.1:" + std::to_string(host_->port());
  server::Host* h = host_.get();
  thread_ = std::thread([h] {
    Status served = h->Run();
    if (!served.ok()) std::fprintf(stderr, "kenning: %s\n", served.ToString().c_str());
  });
  return Status::Ok();
}

void AddSelfStartOptions(CLI::App* cmd, server::HostOptions* host, bool* self_start,
                         bool* data_given) {
  cmd->add_flag("--self-start", *self_start,
                "Start kenning in this process on a free port (temporary --data unless given)");
  cmd->add_option("--data", host->data_dir, "With --self-start: the store's folder")
      ->each([data_given](const std::string&) { *data_given = true; });
  cmd->add_option("--references", host->references,
                  "With --self-start: image folder or reference file (as serve)");
  cmd->add_option("--vectors", host->vectors, "With --self-start: word-vector file")
      ->capture_default_str();
  cmd->add_option("--embedder", host->embedder,
                  "With --self-start: mobilenetv2, gist or ONNX config")
      ->capture_default_str();
  cmd->add_option("--method", host->method, "With --self-start: default or paper")
      ->capture_default_str();
}

}  // namespace kenning::cli
