# Two executables from cli/ (subcommands register themselves through
# cli/command_registry.h, in the order of cli/command_table.cc):
# - kenning-full: every cli/*.cc file, every command;
# - kenning: the commands that need only the store and word-vector files
#   (token, audit, vectors, knowledge) and --help; it hands the others to
#   kenning-full (cli/front/hand_over.cc). Linked with --as-needed, it loads
#   neither OpenCV nor OpenBLAS nor the HTTP service, so it starts in
#   milliseconds (`bench/run --only cli`).
file(GLOB cli_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/cli/*.cc")
list(FILTER cli_srcs EXCLUDE REGEX "_test\\.cc$")
add_executable(kenning-full ${cli_srcs})
target_include_directories(kenning-full PRIVATE "${CMAKE_SOURCE_DIR}")
target_link_libraries(kenning-full PRIVATE kenning_server kenning_client nlohmann_json::nlohmann_json)
kenning_warnings(kenning-full)
kenning_pch(kenning-full EIGEN)

set(front_cmds token audit vectors knowledge)
set(front_srcs "${CMAKE_SOURCE_DIR}/cli/main.cc" "${CMAKE_SOURCE_DIR}/cli/command_registry.cc"
               "${CMAKE_SOURCE_DIR}/cli/command_table.cc" "${CMAKE_SOURCE_DIR}/cli/front/hand_over.cc")
foreach(cmd ${front_cmds})
  list(APPEND front_srcs "${CMAKE_SOURCE_DIR}/cli/${cmd}_command.cc")
endforeach()
add_executable(kenning ${front_srcs})
target_include_directories(kenning PRIVATE "${CMAKE_SOURCE_DIR}")
target_link_libraries(kenning PRIVATE kenning_wordvec kenning_ontology
                                      nlohmann_json::nlohmann_json)
target_link_options(kenning PRIVATE "LINKER:--as-needed")
kenning_warnings(kenning)
add_dependencies(kenning kenning-full)  # `kenning serve` needs it beside kenning

# jemalloc instead of glibc's malloc for the service: its per-thread caches
# take about a tenth off the CPU of an assessment over HTTP, where glibc's
# fast bins are consolidated on every request's larger buffers (bench/run,
# docs/benchmarks.md). Not under the sanitizers, which bring their own allocator.
option(KENNING_JEMALLOC "Link kenning-full with jemalloc (Debian libjemalloc-dev)" ON)
if(KENNING_JEMALLOC AND NOT ENABLE_SANITIZERS)
  find_library(KENNING_JEMALLOC_LIBRARY jemalloc)
  if(KENNING_JEMALLOC_LIBRARY)
    target_link_libraries(kenning-full PRIVATE ${KENNING_JEMALLOC_LIBRARY})
  else()
    message(WARNING "jemalloc not found (apt-get install libjemalloc-dev): kenning uses glibc's "
                    "malloc, which costs throughput")
  endif()
endif()
# Where `kenning serve` finds the page and the OpenAPI document by default.
target_compile_definitions(kenning-full PRIVATE KENNING_WEB_DIR="${CMAKE_SOURCE_DIR}/web"
                           KENNING_OPENAPI_PATH="${CMAKE_SOURCE_DIR}/docs/openapi.yaml")
# build/kenning and build/kenning-full, so scripts and docs can name one place.
set_target_properties(kenning kenning-full PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                      "${CMAKE_BINARY_DIR}")
