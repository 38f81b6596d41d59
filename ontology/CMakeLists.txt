kenning_library(kenning_ontology ontology)
kenning_link(kenning_ontology PUBLIC kenning_base SQLite::SQLite3
                                       PRIVATE nlohmann_json::nlohmann_json PostgreSQL::PostgreSQL)
