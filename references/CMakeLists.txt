# Reference sets: the environments' embedded images, built from image folders
# or imported, their file format and their accuracy.
kenning_library(kenning_references references EIGEN)
kenning_link(kenning_references PUBLIC kenning_vision kenning_search
                                PRIVATE nlohmann_json::nlohmann_json)
