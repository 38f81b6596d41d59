# Word vectors: the .kvec format and its memory-mapped reader, the readers of
# word2vec, GloVe text and wink JSON, nearest words and phrase embedding.
kenning_library(kenning_wordvec wordvec EIGEN)
kenning_link(kenning_wordvec PUBLIC kenning_search PRIVATE nlohmann_json::nlohmann_json)
