# The kenning executable: every cli/*.cc file; subcommands register themselves
# through cli/command_registry.h, so adding a subcommand is adding a file.
file(GLOB cli_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/cli/*.cc")
list(FILTER cli_srcs EXCLUDE REGEX "_test\\.cc$")
add_executable(kenning ${cli_srcs})
target_include_directories(kenning PRIVATE "${CMAKE_SOURCE_DIR}")
find_package(CURL REQUIRED)
target_link_libraries(kenning PRIVATE kenning_server nlohmann_json::nlohmann_json CURL::libcurl)
kenning_warnings(kenning)
# Where `kenning serve` finds the page and the OpenAPI document by default.
target_compile_definitions(kenning PRIVATE KENNING_WEB_DIR="${CMAKE_SOURCE_DIR}/web"
                           KENNING_OPENAPI_PATH="${CMAKE_SOURCE_DIR}/docs/openapi.yaml")
# build/kenning, so scripts and docs can name one place.
set_target_properties(kenning PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
