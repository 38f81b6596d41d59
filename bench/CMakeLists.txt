# Google Benchmark binaries: bench/<name>_bench.cc -> <name>_bench.
file(GLOB bench_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc")
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE kenning_server benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE KENNING_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  kenning_warnings(${name})
endforeach()
