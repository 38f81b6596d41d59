#ifndef KENNING_WORDVEC_VECTOR_READERS_H_
#define KENNING_WORDVEC_VECTOR_READERS_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "base/progress.h"
#include "base/status_or.h"
#include "wordvec/vector_file_writer.h"

namespace kenning::wordvec {

//! Word-vector file formats kenning reads.
enum class VectorFormat {
  kAuto,            //!< detect from the content (DetectVectorFormat)
  kNative,          //!< kenning's .kvec (vector_file_format.h)
  kWord2VecBinary,  //!< "count dim\n" then per word "word " + dim float32 LE [+ "\n"]
  kWord2VecText,    //!< "count dim" line, then "word v1 ... vdim" lines
  kGlove,           //!< "word v1 ... vdim" lines, no header; dim from the first line
  kFastText,        //!< fastText .vec: the word2vec text layout
  kWinkJson,        //!< the wink-embeddings npm JSON (wink_json_reader.h)
};

//! "auto", "kvec", "word2vec-bin", "word2vec-text", "glove", "fasttext", "wink-json".
std::string_view VectorFormatName(VectorFormat format);
//! Inverse of VectorFormatName; InvalidArgument listing the names otherwise.
StatusOr<VectorFormat> ParseVectorFormat(std::string_view name);

//! Guesses the format from the first 64 KiB: the .kvec magic; '{' (wink
//! JSON); a "count dim" first line followed by text rows (word2vec text, or
//! fastText for a .vec file) or by binary data (word2vec binary); otherwise
//! rows of a word and numbers (GloVe). InvalidArgument when nothing fits.
StatusOr<VectorFormat> DetectVectorFormat(const std::filesystem::path& path);

//! What a reader learnt about its source besides the vectors.
struct VectorSourceInfo {
  VectorFormat format = VectorFormat::kAuto;
  std::string sha256;      //!< of the whole source file
  uint64_t bytes = 0;      //!< source file size
  std::string extra_json;  //!< format-specific facts as a JSON object, or empty
};

//! Streams the vectors of `path` (never whole-file in memory) into `writer`
//! in file order, checking as it goes. `format` may be kAuto but not kNative.
//! Errors name the file and the line, byte offset or word: truncated file,
//! wrong number of values, non-numeric value, duplicate word, NaN/Inf, a
//! vector whose length overflows float.
//! `progress` (may be null) receives bytes read out of the file size.
StatusOr<VectorSourceInfo> ReadVectorSource(const std::filesystem::path& path, VectorFormat format,
                                            VectorFileWriter& writer, Progress* progress);

}  // namespace kenning::wordvec

#endif  // KENNING_WORDVEC_VECTOR_READERS_H_
