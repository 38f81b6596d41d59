kenning_library(kenning_embeddings embeddings EIGEN)
kenning_link(kenning_embeddings PUBLIC kenning_base Eigen3::Eigen ${OpenCV_LIBS}
                                         PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(kenning_embeddings SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})

# Exact kNN's matrix products go through OpenBLAS (libopenblas0-pthread) when it
# is installed: Debian's reference libblas3 is ~50x slower and is never used.
# Without OpenBLAS, Eigen's own GEMM is the fallback.
find_library(KENNING_OPENBLAS openblas HINTS /usr/lib/x86_64-linux-gnu/openblas-pthread)
find_path(KENNING_OPENBLAS_INCLUDE cblas.h PATH_SUFFIXES x86_64-linux-gnu/openblas-pthread)
if(KENNING_OPENBLAS AND KENNING_OPENBLAS_INCLUDE)
  target_link_libraries(kenning_embeddings PRIVATE ${KENNING_OPENBLAS})
  target_include_directories(kenning_embeddings SYSTEM PRIVATE ${KENNING_OPENBLAS_INCLUDE})
  target_compile_definitions(kenning_embeddings PRIVATE KENNING_HAVE_OPENBLAS=1)
endif()
