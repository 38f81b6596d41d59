kenning_library(kenning_ontology ontology)
kenning_link(kenning_ontology PUBLIC kenning_base SQLite::SQLite3
                                       PRIVATE nlohmann_json::nlohmann_json)

# The PostgreSQL store: its own library, so that a program without it (the
# light `kenning`) loads no libpq. A program with it calls
# ontology::EnablePostgresStores() before OpenStoreAt.
kenning_library(kenning_postgres ontology/postgres)
kenning_link(kenning_postgres PUBLIC kenning_ontology PRIVATE PostgreSQL::PostgreSQL)
