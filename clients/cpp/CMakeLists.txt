# The C++ client library for robots (libcurl and nlohmann/json only) and its
# example program; `kenning demo` and `kenning replay` use it too.
find_package(CURL REQUIRED)
add_library(kenning_client STATIC kenning_client.cc)
target_include_directories(kenning_client PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(kenning_client PUBLIC CURL::libcurl nlohmann_json::nlohmann_json)
kenning_warnings(kenning_client)

add_executable(kenning-client-example example.cc)
target_link_libraries(kenning-client-example PRIVATE kenning_client)
kenning_warnings(kenning-client-example)
set_target_properties(kenning-client-example PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                        "${CMAKE_BINARY_DIR}")
