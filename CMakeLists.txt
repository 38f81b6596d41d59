cmake_minimum_required(VERSION 3.25)
# RelWithDebInfo carries line tables only (-g1): enough for perf, gdb
# backtraces and sanitizer reports, while full DWARF makes every object take a
# third longer to compile and link.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING
    "Flags of the RelWithDebInfo build (line tables only)")
project(kenning VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(ENABLE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KENNING_BUILD_TESTS "Build the GoogleTest binaries" ON)
option(KENNING_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(KENNING_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
set(KENNING_SHARED "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the shared data set, model and metadata (read in place, never copied)")

# Fuzzing: every object carries coverage instrumentation (fuzzer-no-link),
# only the targets in tests/fuzz link the libFuzzer driver. ASan + UBSan are
# part of it: a fuzzer without them finds little but plain crashes.
if(KENNING_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KENNING_BUILD_FUZZ=ON needs clang (libFuzzer), not "
                        "${CMAKE_CXX_COMPILER_ID}: configure a fresh build directory with "
                        "-DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(ENABLE_SANITIZERS ON)
  add_compile_options(-fsanitize=fuzzer-no-link
    -fsanitize-coverage-ignorelist=${CMAKE_SOURCE_DIR}/tests/fuzz/coverage_ignorelist.txt)
endif()

if(ENABLE_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs dnn videoio)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PostgreSQL REQUIRED)  # libpq, for ontology/postgres/postgres_store.h
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(CLI11 QUIET CONFIG)
find_package(PkgConfig REQUIRED)
# XNNPACK runs int8 ONNX models (vision/quantized_net.h); Debian ships no CMake
# or pkg-config file for it.
find_library(XNNPACK_LIBRARY XNNPACK REQUIRED)
find_path(XNNPACK_INCLUDE_DIR xnnpack.h REQUIRED)

# Warnings as errors apply to kenning's own targets only (not to system headers).
function(kenning_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wno-missing-field-initializers)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false positives inside Eigen expression templates, and,
    # once <string> comes from the precompiled header, on std::string's
    # inlined memcpy (array-bounds, stringop-overflow/overread; GCC stops
    # treating those inlined frames as system code). The clang sanitizer
    # build keeps -Warray-bounds, and ASan checks the real accesses.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-array-bounds
                                             -Wno-stringop-overflow -Wno-stringop-overread)
  endif()
endfunction()

# The headers nearly every translation unit parses (the standard library,
# nlohmann/json, and Eigen or GoogleTest where the target has them), compiled
# once per target. kenning's own headers never go in: an edit to one of them
# would rebuild everything. Pass EIGEN and/or GTEST for targets that use them.
option(KENNING_PCH "Precompile the common third-party headers per target" ON)
function(kenning_pch target)
  if(NOT KENNING_PCH)
    return()
  endif()
  set(headers <algorithm> <atomic> <chrono> <cmath> <cstdint> <cstring> <filesystem> <fstream>
              <functional> <map> <memory> <mutex> <optional> <random> <regex> <sstream> <string>
              <string_view> <thread> <vector> <nlohmann/json.hpp>)
  if("EIGEN" IN_LIST ARGN)
    list(APPEND headers <Eigen/Core>)
  endif()
  if("GTEST" IN_LIST ARGN)
    list(APPEND headers <gtest/gtest.h>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
endfunction()

# One static library per folder. Sources are the folder's *.cc files except *_test.cc.
function(kenning_library name folder)
  set(pch_options ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${folder}/*.cc")
  list(FILTER srcs EXCLUDE REGEX "_test\\.cc$")
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC "${CMAKE_SOURCE_DIR}")
    kenning_warnings(${name})
    kenning_pch(${name} ${pch_options})
  else()
    # A layer with no compiled code yet still carries its dependencies.
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE "${CMAKE_SOURCE_DIR}")
  endif()
endfunction()

# target_link_libraries that also works while a layer is still header-only
# (an INTERFACE library): every dependency then becomes an interface one.
function(kenning_link name)
  get_target_property(type ${name} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    list(FILTER ARGN EXCLUDE REGEX "^(PUBLIC|PRIVATE)$")
    target_link_libraries(${name} INTERFACE ${ARGN})
  else()
    target_link_libraries(${name} ${ARGN})
  endif()
endfunction()

add_subdirectory(base)
add_subdirectory(search)
add_subdirectory(wordvec)
add_subdirectory(vision)
add_subdirectory(references)
add_subdirectory(ontology)
add_subdirectory(reasoning)
add_subdirectory(server)
add_subdirectory(clients/cpp)
add_subdirectory(cli)

if(KENNING_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(KENNING_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(KENNING_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
