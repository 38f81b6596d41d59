kenning_library(kenning_base base)
target_link_libraries(kenning_base PUBLIC Threads::Threads OpenSSL::Crypto)
target_compile_definitions(kenning_base PUBLIC KENNING_DEFAULT_SHARED="${KENNING_SHARED}"
                                                KENNING_VERSION="${PROJECT_VERSION}")
