// `kenning vectors`: convert word-vector files to .kvec, describe them, and
// query nearest neighbours of words and phrases.

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "base/progress.h"
#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "wordvec/phrase_embedder.h"
#include "wordvec/vector_file_import.h"
#include "wordvec/word_vectors.h"

namespace kenning::cli {
namespace {

struct VectorsOptions {
  std::string source;
  std::string output;
  std::string format = "auto";
  bool no_progress = false;
  bool sync = false;
  std::string file;
  bool verify = false;
  std::string query;
  size_t k = 10;
};

void RunImport(const VectorsOptions& o) {
  StatusOr<wordvec::VectorFormat> format = wordvec::ParseVectorFormat(o.format);
  if (!format.ok()) Fail(format.status());
  std::error_code ec;
  uint64_t total = std::filesystem::file_size(o.source, ec);
  if (ec) Fail(NotFoundError("cannot read '" + o.source + "': " + ec.message()));
  auto start = std::chrono::steady_clock::now();
  Progress progress("importing " + std::filesystem::path(o.source).filename().string(), total);
  if (o.no_progress) progress.set_plain(true);
  StatusOr<wordvec::VectorImportResult> result =
      wordvec::ImportVectorFile(o.source, o.output, *format, &progress, o.sync);
  if (!result.ok()) Fail(result.status());
  progress.Finish();
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %s: %llu words x %u dimensions from %s (%s) in %.2f s\n", o.output.c_str(),
              static_cast<unsigned long long>(result->count), result->dim, o.source.c_str(),
              std::string(wordvec::VectorFormatName(result->format)).c_str(), seconds);
}

wordvec::WordVectors OpenOrFail(const std::string& path) {
  StatusOr<wordvec::WordVectors> vectors = wordvec::WordVectors::Load(path);
  if (!vectors.ok()) Fail(vectors.status());
  return std::move(vectors).value();
}

void RunInfo(const VectorsOptions& o) {
  wordvec::WordVectors vectors = OpenOrFail(o.file);
  const wordvec::VectorFileInfo& info = vectors.info();
  std::printf("file:            %s\n", o.file.c_str());
  std::printf("format version:  %u\n", info.format_version);
  std::printf("words:           %zu\n", vectors.size());
  std::printf("dimension:       %zu\n", vectors.dim());
  std::printf("source:          %s (%s, %llu bytes)\n", info.source_file.c_str(),
              info.source_format.c_str(), static_cast<unsigned long long>(info.source_bytes));
  std::printf("source sha256:   %s\n", info.source_sha256.c_str());
  std::printf("created:         %s\n", info.created.c_str());
  if (o.verify) {
    Status s = vectors.Verify();
    if (!s.ok()) Fail(s);
    std::printf("verified:        every word, offset, norm and hash entry\n");
  }
}

void RunNeighbors(const VectorsOptions& o) {
  wordvec::WordVectors vectors = OpenOrFail(o.file);
  wordvec::PhraseEmbedder embedder(vectors);
  StatusOr<wordvec::PhraseEmbedding> phrase = embedder.Embed(o.query);
  if (!phrase.ok()) Fail(phrase.status());
  StatusOr<std::vector<wordvec::Neighbor>> neighbors =
      vectors.Nearest(phrase->vector, o.k, phrase->word_indices);
  if (!neighbors.ok()) Fail(neighbors.status());
  std::printf("%s -> %s\n", o.query.c_str(), wordvec::DescribeWords(*phrase, vectors).c_str());
  std::printf("  %-24s %7s %8s\n", "word", "cosine", "rank");
  for (const wordvec::Neighbor& n : *neighbors) {
    std::printf("  %-24s %7.4f %8zu\n", std::string(vectors.word(n.index)).c_str(), n.similarity,
                n.index);
  }
}

CommandRegistration reg(Command("vectors").order, [](CLI::App& root) {
  auto options = std::make_shared<VectorsOptions>();
  CLI::App* vectors = AddCommand(root, "vectors");
  vectors->require_subcommand(1);

  CLI::App* import = vectors->add_subcommand(
      "import", "convert word2vec/GloVe/fastText/wink JSON vectors to kenning's .kvec file");
  import->add_option("source", options->source, "the source vector file")
      ->required()
      ->check(CLI::ExistingFile);
  import->add_option("-o,--output", options->output, "the .kvec file to write")->required();
  import
      ->add_option("--format", options->format,
                   "auto|word2vec-bin|word2vec-text|glove|fasttext|wink-json")
      ->capture_default_str();
  import->add_flag("--no-progress", options->no_progress, "plain progress lines, no bar");
  import->add_flag("--sync", options->sync,
                   "write the file through to disk before renaming it into place (survives a "
                   "power loss; runs at the disk's speed)");
  import->callback([options] { RunImport(*options);
});

CLI::App* info = vectors->add_subcommand("info", "vocabulary size, dimension and provenance");
info->add_option("file", options->file, "a .kvec (or any vector) file")
    ->required()
    ->check(CLI::ExistingFile);
info->add_flag("--verify", options->verify, "also read and check every entry");
info->callback([options] { RunInfo(*options); });

CLI::App* neighbors =
    vectors->add_subcommand("neighbors", "nearest words to a word or phrase (cosine)");
neighbors->add_option("file", options->file, "a .kvec (or any vector) file")
    ->required()
    ->check(CLI::ExistingFile);
neighbors->add_option("query", options->query, "a word or phrase, e.g. \"living room\"")
    ->required();
neighbors->add_option("-k", options->k, "how many neighbours")
    ->capture_default_str()
    ->check(CLI::Range(1, 1000));
neighbors->callback([options] { RunNeighbors(*options); });
});

}  // namespace
}  // namespace kenning::cli
