#include "wordvec/vector_file_import.h"

#include "wordvec/vector_file_writer.h"

namespace kenning::wordvec {

StatusOr<VectorSourceInfo> WriteVectorSource(const std::filesystem::path& source,
                                             VectorFormat format, VectorFileWriter& writer,
                                             Progress* progress) {
  KENNING_ASSIGN_OR_RETURN(VectorSourceInfo info,
                           ReadVectorSource(source, format, writer, progress));
  VectorFileMetadata metadata;
  metadata.source_file = source.filename().string();
  metadata.source_format = std::string(VectorFormatName(info.format));
  metadata.source_sha256 = info.sha256;
  metadata.source_bytes = info.bytes;
  metadata.extra_json = info.extra_json;
  KENNING_RETURN_IF_ERROR(writer.Finish(std::move(metadata)));
  return info;
}

StatusOr<VectorImportResult> ImportVectorFile(const std::filesystem::path& source,
                                              const std::filesystem::path& output,
                                              VectorFormat format, Progress* progress,
                                              bool sync_to_disk) {
  if (format == VectorFormat::kAuto) {
    KENNING_ASSIGN_OR_RETURN(format, DetectVectorFormat(source));
  }
  std::error_code ec;
  if (std::filesystem::equivalent(source, output, ec)) {
    return InvalidArgumentError("the output '" + output.string() + "' is the source file");
  }
  KENNING_ASSIGN_OR_RETURN(std::unique_ptr<VectorFileWriter> writer,
                           VectorFileWriter::CreateFile(output, sync_to_disk));
  KENNING_ASSIGN_OR_RETURN(VectorSourceInfo info,
                           WriteVectorSource(source, format, *writer, progress));
  VectorImportResult result;
  result.format = info.format;
  result.count = writer->size();
  result.dim = writer->dim();
  result.source_sha256 = info.sha256;
  return result;
}

}  // namespace kenning::wordvec
