# One GoogleTest binary per layer: tests/<folder>/*_test.cc -> <folder>_tests.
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
  gtest_discover_tests(${folder}_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "KENNING_BINARY_DIR=${CMAKE_BINARY_DIR}")
endfunction()

kenning_test_binary(base kenning_base)
kenning_test_binary(embeddings kenning_embeddings)
kenning_test_binary(ontology kenning_ontology)
kenning_test_binary(reasoning kenning_reasoning)
kenning_test_binary(server kenning_server)
