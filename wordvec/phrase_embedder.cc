#include "wordvec/phrase_embedder.h"

#include <algorithm>
#include <limits>

namespace kenning::wordvec {
namespace {

bool IsSeparator(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '_' || c == '-' || c == '/';
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

}  // namespace

std::vector<std::string> PhraseOptions::DefaultFillers() {
  return {"in",           "the",      "of",       "a",         "an",     "and",   "environment",
          "environments", "area",     "areas",    "place",     "places", "scene", "scenes",
          "type",         "types",    "on",       "at",        "with",   "for",   "or",
          "setting",      "settings", "location", "locations", "kind",   "kinds"};
}

PhraseEmbedder::PhraseEmbedder(const WordVectors& vectors, PhraseOptions options)
    : vectors_(vectors), options_(std::move(options)) {
  for (std::string& f : options_.fillers) f = AsciiLower(f);
}

std::vector<std::string> PhraseEmbedder::Tokenize(std::string_view phrase) {
  // Places365 names start with their first letter: "/f/forest/broadleaf".
  if (phrase.size() >= 3 && phrase[0] == '/' && phrase[2] == '/') phrase.remove_prefix(3);
  std::vector<std::string> tokens;
  size_t i = 0;
  while (i < phrase.size()) {
    while (i < phrase.size() && IsSeparator(phrase[i])) ++i;
    size_t start = i;
    while (i < phrase.size() && !IsSeparator(phrase[i])) ++i;
    if (i > start) tokens.emplace_back(phrase.substr(start, i - start));
  }
  return tokens;
}

bool PhraseEmbedder::IsFiller(std::string_view lower_token) const {
  return std::find(options_.fillers.begin(), options_.fillers.end(), lower_token) !=
         options_.fillers.end();
}

std::vector<size_t> PhraseEmbedder::SplitCompound(std::string_view token) const {
  const std::string lower = AsciiLower(token);
  const size_t n = lower.size();
  if (n < 2 * options_.min_piece_bytes) return {};
  // best[i]: the best split of lower[0, i): (pieces, rank of its rarest piece).
  struct Cell {
    size_t pieces = std::numeric_limits<size_t>::max();
    size_t worst_rank = 0;
    size_t from = 0;   // start of the last piece
    size_t index = 0;  // word index of the last piece
  };
  std::vector<Cell> best(n + 1);
  best[0].pieces = 0;
  for (size_t end = options_.min_piece_bytes; end <= n; ++end) {
    for (size_t start = 0; start + options_.min_piece_bytes <= end; ++start) {
      if (best[start].pieces == std::numeric_limits<size_t>::max()) continue;
      if (start == 0 && end == n) continue;  // the whole token is not a split
      std::optional<size_t> piece =
          vectors_.FindExact(std::string_view(lower).substr(start, end - start));
      if (!piece || *piece >= options_.max_piece_rank) continue;
      Cell candidate{best[start].pieces + 1, std::max(best[start].worst_rank, *piece), start,
                     *piece};
      Cell& cell = best[end];
      if (candidate.pieces < cell.pieces ||
          (candidate.pieces == cell.pieces && candidate.worst_rank < cell.worst_rank)) {
        cell = candidate;
      }
    }
  }
  if (best[n].pieces == std::numeric_limits<size_t>::max()) return {};
  std::vector<size_t> pieces;
  for (size_t end = n; end > 0; end = best[end].from) pieces.push_back(best[end].index);
  std::reverse(pieces.begin(), pieces.end());
  return pieces;
}

bool PhraseEmbedder::Resolve(const std::string& token, std::vector<size_t>* indices) const {
  StatusOr<size_t> whole = vectors_.Find(token);
  const bool common = whole.ok() && *whole < options_.min_split_rank;
  if (!common) {
    std::vector<size_t> pieces = SplitCompound(token);
    if (!pieces.empty()) {
      size_t worst = *std::max_element(pieces.begin(), pieces.end());
      if (!whole.ok() ||
          static_cast<double>(*whole) > options_.split_rank_ratio * static_cast<double>(worst)) {
        indices->insert(indices->end(), pieces.begin(), pieces.end());
        return true;
      }
    }
  }
  if (!whole.ok()) return false;
  indices->push_back(*whole);
  return true;
}

StatusOr<PhraseEmbedding> PhraseEmbedder::Embed(std::string_view phrase) const {
  std::vector<std::string> tokens = Tokenize(phrase);
  if (tokens.empty()) {
    return InvalidArgumentError("the phrase '" + std::string(phrase) + "' has no words");
  }
  PhraseEmbedding out;
  out.vector = search::Vector::Zero(static_cast<Eigen::Index>(vectors_.dim()));
  for (const std::string& token : tokens) {
    if (IsFiller(AsciiLower(token))) {
      out.dropped.push_back(token);
      continue;
    }
    std::vector<size_t> indices;
    if (!Resolve(token, &indices)) {
      out.unknown.push_back(token);
      continue;
    }
    for (size_t index : indices) {
      float norm = vectors_.norm(index);
      if (norm <= 0.0f) continue;  // a zero row carries no direction
      out.vector += vectors_.vector(index) / norm;
      out.used.push_back({token, index});
      out.word_indices.push_back(index);
    }
  }
  if (out.used.empty()) {
    if (out.unknown.empty()) {
      return InvalidArgumentError("the phrase '" + std::string(phrase) +
                                  "' has only filler words (" + Join(out.dropped) +
                                  "); name the environment itself");
    }
    return NotFoundError("no word of '" + std::string(phrase) +
                         "' is in the vocabulary (unknown: " + Join(out.unknown) +
                         (out.dropped.empty() ? "" : "; dropped fillers: " + Join(out.dropped)) +
                         "); rephrase it with common words");
  }
  float norm = out.vector.norm();
  if (!(norm > 1e-6f)) {
    return InvalidArgumentError("the word vectors of '" + std::string(phrase) +
                                "' cancel out; rephrase it");
  }
  out.vector /= norm;
  return out;
}

std::string DescribeWords(const PhraseEmbedding& phrase, const WordVectors& vectors) {
  std::string out;
  for (size_t i = 0; i < phrase.used.size(); ++i) {
    const PhraseWord& w = phrase.used[i];
    std::string_view word = vectors.word(w.index);
    out += (i == 0 ? "" : " + ") + std::string(word);
    bool last_of_token = i + 1 == phrase.used.size() || phrase.used[i + 1].token != w.token;
    bool first_of_token = i == 0 || phrase.used[i - 1].token != w.token;
    if (last_of_token && !(first_of_token && word == w.token)) out += " (from " + w.token + ")";
  }
  if (!phrase.unknown.empty()) out += "; unknown: " + Join(phrase.unknown);
  if (!phrase.dropped.empty()) out += "; dropped: " + Join(phrase.dropped);
  return out;
}

}  // namespace kenning::wordvec
