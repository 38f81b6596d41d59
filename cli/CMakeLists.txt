# The kenning executable: every cli/*.cc file; subcommands register themselves
# through cli/command_registry.h, so adding a subcommand is adding a file.
file(GLOB cli_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/cli/*.cc")
list(FILTER cli_srcs EXCLUDE REGEX "_test\\.cc$")
add_executable(kenning ${cli_srcs})
target_include_directories(kenning PRIVATE "${CMAKE_SOURCE_DIR}")
find_package(CURL REQUIRED)
target_link_libraries(kenning PRIVATE kenning_server nlohmann_json::nlohmann_json CURL::libcurl)
kenning_warnings(kenning)
kenning_pch(kenning EIGEN)
# jemalloc instead of glibc's malloc for the service: its per-thread caches
# take about a tenth off the CPU of an assessment over HTTP, where glibc's
# fast bins are consolidated on every request's larger buffers (bench/run,
# README "HTTP"). Not under the sanitizers, which bring their own allocator.
option(KENNING_JEMALLOC "Link the kenning executable with jemalloc (Debian libjemalloc-dev)" ON)
if(KENNING_JEMALLOC AND NOT ENABLE_SANITIZERS)
  find_library(KENNING_JEMALLOC_LIBRARY jemalloc)
  if(KENNING_JEMALLOC_LIBRARY)
    target_link_libraries(kenning PRIVATE ${KENNING_JEMALLOC_LIBRARY})
  else()
    message(WARNING "jemalloc not found (apt-get install libjemalloc-dev): kenning uses glibc's "
                    "malloc, which costs throughput")
  endif()
endif()
# Where `kenning serve` finds the page and the OpenAPI document by default.
target_compile_definitions(kenning PRIVATE KENNING_WEB_DIR="${CMAKE_SOURCE_DIR}/web"
                           KENNING_OPENAPI_PATH="${CMAKE_SOURCE_DIR}/docs/openapi.yaml")
# build/kenning, so scripts and docs can name one place.
set_target_properties(kenning PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
