kenning_library(kenning_embeddings embeddings)
kenning_link(kenning_embeddings PUBLIC kenning_base Eigen3::Eigen ${OpenCV_LIBS}
                                         PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(kenning_embeddings SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
