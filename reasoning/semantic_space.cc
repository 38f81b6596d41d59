#include "reasoning/semantic_space.h"

namespace kenning::reasoning {

SemanticSpace::SemanticSpace(const wordvec::WordVectors& vectors, wordvec::PhraseOptions options)
    : vectors_(vectors), phrases_(vectors, std::move(options)) {}

StatusOr<PhraseVectors> SemanticSpace::Embed(std::string_view phrase) const {
  KENNING_ASSIGN_OR_RETURN(wordvec::PhraseEmbedding e, phrases_.Embed(phrase));
  PhraseVectors out;
  out.unit = e.vector;
  out.raw = search::Vector::Zero(static_cast<Eigen::Index>(vectors_.dim()));
  for (size_t index : e.word_indices) out.raw += vectors_.vector(index);
  out.raw /= static_cast<float>(e.word_indices.size());
  out.words = wordvec::DescribeWords(e, vectors_);
  return out;
}

std::string SemanticSpace::version() const {
  const wordvec::VectorFileInfo& info = vectors_.info();
  std::string sha = info.source_sha256.substr(0, 12);
  return info.source_file + (sha.empty() ? "" : "@" + sha);
}

}  // namespace kenning::reasoning
