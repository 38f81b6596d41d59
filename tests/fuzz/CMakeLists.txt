# libFuzzer targets: tests/fuzz/<name>_fuzz.cc -> <name>_fuzz, each with a seed
# corpus in tests/fuzz/corpus/<name>/. scripts/fuzz runs them; the libraries
# they link are built with -fsanitize=fuzzer-no-link (root CMakeLists.txt).
function(kenning_fuzz_target name)
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  kenning_warnings(${name}_fuzz)
endfunction()

kenning_fuzz_target(request_body kenning_server)
kenning_fuzz_target(vector_readers kenning_wordvec)
kenning_fuzz_target(kvec kenning_wordvec)
kenning_fuzz_target(statement_parser kenning_ontology)
kenning_fuzz_target(knowledge_import kenning_ontology)
kenning_fuzz_target(image_decoder kenning_vision)
kenning_fuzz_target(audit_chain kenning_ontology)
kenning_fuzz_target(onnx_model kenning_vision)
