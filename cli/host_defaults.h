#ifndef KENNING_CLI_HOST_DEFAULTS_H_
#define KENNING_CLI_HOST_DEFAULTS_H_

#include "server/host.h"

namespace kenning::cli {

//! Host options that serve this build's page and OpenAPI file: kenning-full
//! is compiled with their paths (cli/CMakeLists.txt).
inline server::HostOptions BuiltHostOptions() {
  server::HostOptions options;
  options.web_dir = KENNING_WEB_DIR;
  options.openapi_path = KENNING_OPENAPI_PATH;
  return options;
}

}  // namespace kenning::cli

#endif  // KENNING_CLI_HOST_DEFAULTS_H_
