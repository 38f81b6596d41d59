kenning_library(kenning_server server EIGEN)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
kenning_link(kenning_server PUBLIC kenning_reasoning kenning_postgres nlohmann_json::nlohmann_json
             PRIVATE PkgConfig::HTTPLIB)
# PkgConfig::HTTPLIB carries the defines its compiled part was built with.
