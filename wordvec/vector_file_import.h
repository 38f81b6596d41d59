#ifndef KENNING_WORDVEC_VECTOR_FILE_IMPORT_H_
#define KENNING_WORDVEC_VECTOR_FILE_IMPORT_H_

#include <cstdint>
#include <filesystem>
#include <string>

#include "base/progress.h"
#include "base/status_or.h"
#include "wordvec/vector_file_writer.h"
#include "wordvec/vector_readers.h"

namespace kenning::wordvec {

//! What ImportVectorFile wrote.
struct VectorImportResult {
  VectorFormat format = VectorFormat::kAuto;  //!< the source format (detected or given)
  uint64_t count = 0;
  uint32_t dim = 0;
  std::string source_sha256;
};

//! Reads `source` into `writer` and finishes it with the source's provenance
//! (file name, format, SHA-256, size). The common core of ImportVectorFile
//! and WordVectors::Load.
StatusOr<VectorSourceInfo> WriteVectorSource(const std::filesystem::path& source,
                                             VectorFormat format, VectorFileWriter& writer,
                                             Progress* progress);

//! Converts `source` (any format of vector_readers.h; kAuto detects it) into
//! the .kvec file `output` in one streaming pass. `output` appears atomically
//! (temporary file + rename) and only when the whole source was valid; an
//! existing `output` is replaced. `progress` (may be null) sees source bytes.
//! `sync_to_disk`: see VectorFileWriter::CreateFile.
StatusOr<VectorImportResult> ImportVectorFile(const std::filesystem::path& source,
                                              const std::filesystem::path& output,
                                              VectorFormat format, Progress* progress,
                                              bool sync_to_disk = false);

}  // namespace kenning::wordvec

#endif  // KENNING_WORDVEC_VECTOR_FILE_IMPORT_H_
