# Images: decoding, resizing, thumbnails, camera sweeps and video frames, and
# the visual embedders (GIST; ONNX models through XNNPACK's int8 operators or
# OpenCV DNN).
kenning_library(kenning_vision vision EIGEN)
kenning_link(kenning_vision PUBLIC kenning_search ${OpenCV_LIBS}
                            PRIVATE nlohmann_json::nlohmann_json ${XNNPACK_LIBRARY})
target_include_directories(kenning_vision SYSTEM PRIVATE ${XNNPACK_INCLUDE_DIR})
target_include_directories(kenning_vision SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
