# Vectors and the search over them: the float and half kernels, batched
# scans, exact and approximate (HNSW) kNN, the kernel width's calibration.
kenning_library(kenning_search search EIGEN)
kenning_link(kenning_search PUBLIC kenning_base Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)

# Exact kNN's matrix products go through OpenBLAS (libopenblas0-pthread) when it
# is installed: Debian's reference libblas3 is ~50x slower and is never used.
# Without OpenBLAS, Eigen's own GEMM is the fallback.
find_library(KENNING_OPENBLAS openblas HINTS /usr/lib/x86_64-linux-gnu/openblas-pthread)
find_path(KENNING_OPENBLAS_INCLUDE cblas.h PATH_SUFFIXES x86_64-linux-gnu/openblas-pthread)
if(KENNING_OPENBLAS AND KENNING_OPENBLAS_INCLUDE)
  target_link_libraries(kenning_search PRIVATE ${KENNING_OPENBLAS})
  target_include_directories(kenning_search SYSTEM PRIVATE ${KENNING_OPENBLAS_INCLUDE})
  target_compile_definitions(kenning_search PRIVATE KENNING_HAVE_OPENBLAS=1)
endif()
