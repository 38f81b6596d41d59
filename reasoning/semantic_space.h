#ifndef KENNING_REASONING_SEMANTIC_SPACE_H_
#define KENNING_REASONING_SEMANTIC_SPACE_H_

#include <string>
#include <string_view>

#include "base/status_or.h"
#include "reasoning/method.h"
#include "search/types.h"
#include "wordvec/phrase_embedder.h"
#include "wordvec/word_vectors.h"

namespace kenning::reasoning {

//! A phrase in the word space, in both forms the methods use.
struct PhraseVectors {
  search::Vector raw;   //!< mean of the words' raw vectors (the paper's Euclidean space)
  search::Vector unit;  //!< unit mean of unit word vectors (cosine)
  std::string words;    //!< how the phrase was formed, for explanations
};

//! Embeds concept and environment names with a PhraseEmbedder. Holds
//! references: the WordVectors must outlive it. Thread-safe (const).
class SemanticSpace {
 public:
  SemanticSpace(const wordvec::WordVectors& vectors, wordvec::PhraseOptions options = {});

  //! NotFound / InvalidArgument from PhraseEmbedder (no known word, only fillers).
  StatusOr<PhraseVectors> Embed(std::string_view phrase) const;

  //! The form `method` compares (raw for the Euclidean kernel, unit for cosine).
  static const search::Vector& For(const PhraseVectors& p, const MethodConfig& method) {
    return method.semantic == SemanticRelatedness::kCosine ? p.unit : p.raw;
  }

  std::string version() const;  //!< the vector file's source and checksum
  size_t dim() const { return vectors_.dim(); }

 private:
  const wordvec::WordVectors& vectors_;
  wordvec::PhraseEmbedder phrases_;
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_SEMANTIC_SPACE_H_
