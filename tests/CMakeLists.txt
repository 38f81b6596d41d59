# One GoogleTest binary per layer: tests/<folder>/*_test.cc -> <folder>_tests.
# Precompiled with Eigen's headers when the layer under test links Eigen.
function(kenning_test_binary folder)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc")
  if(NOT srcs)
    return()
  endif()
  add_executable(${folder}_tests ${srcs})
  target_link_libraries(${folder}_tests PRIVATE ${ARGN} GTest::gtest GTest::gtest_main
                                                nlohmann_json::nlohmann_json)
  target_compile_definitions(${folder}_tests PRIVATE
      KENNING_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      KENNING_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      KENNING_BINARY_DIR="${CMAKE_BINARY_DIR}")
  kenning_warnings(${folder}_tests)
  if(folder MATCHES "^(search|wordvec|vision|references|reasoning|server)$")
    kenning_pch(${folder}_tests GTEST EIGEN)
  else()
    kenning_pch(${folder}_tests GTEST)
  endif()
  gtest_discover_tests(${folder}_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "KENNING_BINARY_DIR=${CMAKE_BINARY_DIR}"
                                  ${KENNING_TEST_PROPERTIES_${folder}})
endfunction()

kenning_test_binary(base kenning_base)
kenning_test_binary(search kenning_search)
kenning_test_binary(wordvec kenning_wordvec)
kenning_test_binary(vision kenning_vision)
kenning_test_binary(references kenning_references)
# The dot-product, exp and weighted-sum kernels again on the lesser paths the processor also runs
# (search/dot_product.h: KENNING_ISA), so each path keeps its promises.
foreach(isa avx2 portable)
  add_test(NAME dot_product_kernels_${isa}
           COMMAND search_tests --gtest_filter=DotProduct*:BatchedScan*:NegativeExp*:WeightedSumOfRows*)
  set_tests_properties(dot_product_kernels_${isa} PROPERTIES ENVIRONMENT "KENNING_ISA=${isa}")
endforeach()
# The store tests run on SQLite and on a real PostgreSQL. ctest runs each test in a process of its
# own, so one cluster serves them all: started before the first, stopped after the last
# (tests/ontology/fixture/postgres_test_cluster.cc); run by hand, the binary starts its own.
add_executable(postgres_test_cluster ontology/fixture/postgres_test_cluster.cc
                                     ontology/postgres_cluster.cc)
target_link_libraries(postgres_test_cluster PRIVATE kenning_base PostgreSQL::PostgreSQL)
kenning_warnings(postgres_test_cluster)
foreach(step start stop)
  add_test(NAME postgres_cluster_${step}
           COMMAND postgres_test_cluster ${step} ${CMAKE_BINARY_DIR}/postgres-test-cluster)
endforeach()
set_tests_properties(postgres_cluster_start PROPERTIES FIXTURES_SETUP postgres)
set_tests_properties(postgres_cluster_stop PROPERTIES FIXTURES_CLEANUP postgres)
set(KENNING_TEST_PROPERTIES_ontology FIXTURES_REQUIRED postgres)
kenning_test_binary(ontology kenning_postgres PostgreSQL::PostgreSQL)
kenning_test_binary(reasoning kenning_reasoning)
# tests/cli/ runs the built kenning executable.
kenning_test_binary(cli kenning_references kenning_wordvec kenning_ontology)
if(TARGET cli_tests)
  add_dependencies(cli_tests kenning)
endif()
find_package(CURL REQUIRED)
# tests/server/ also runs replicas of the built kenning on the shared PostgreSQL (fleet_test.cc).
set(KENNING_TEST_PROPERTIES_server FIXTURES_REQUIRED postgres)
kenning_test_binary(server kenning_server kenning_postgres CURL::libcurl PostgreSQL::PostgreSQL)
target_sources(server_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ontology/store_backends.cc
                                    ${CMAKE_CURRENT_SOURCE_DIR}/ontology/postgres_cluster.cc)
# tests/server/ also runs the built kenning (kill -9, start-up faults).
add_dependencies(server_tests kenning)

# The client libraries against a real `kenning serve` (tests/clients/): C++
# (with the server tests' process and HTTP helpers) and Python.
kenning_test_binary(clients kenning_client kenning_ontology CURL::libcurl)
if(TARGET clients_tests)
  target_sources(clients_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/server/serve_process.cc
                                       ${CMAKE_CURRENT_SOURCE_DIR}/server/http_client.cc)
  add_dependencies(clients_tests kenning)
endif()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME python_client
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/clients/python_client_test.py)
  set_tests_properties(python_client PROPERTIES TIMEOUT 300
      ENVIRONMENT "KENNING_BINARY_DIR=${CMAKE_BINARY_DIR}")
endif()

# The expert page in a real Chromium against a real `kenning serve`
# (tests/web/web_test.mjs); exits 77 without chromium, npm packages or ../shared.
find_program(KENNING_NODE node)
if(KENNING_NODE)
  add_test(NAME web_browser COMMAND ${KENNING_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/web_test.mjs)
  set_tests_properties(web_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE
      ENVIRONMENT "KENNING_BINARY_DIR=${CMAKE_BINARY_DIR};KENNING_SOURCE_DIR=${CMAKE_SOURCE_DIR};KENNING_SHARED=${KENNING_SHARED}")
endif()
