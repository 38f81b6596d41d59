// `kenning knowledge import --replace` on arbitrary file contents:
// KnowledgeFromJson, then SqliteStore::ImportKnowledge into one SQLite store
// in a temporary directory (replace mode, so every input starts from an
// empty knowledge base). What the store accepts must survive the documented
// round trip: export, import the exported file, export again, same text.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "ontology/knowledge_json.h"
#include "ontology/sqlite_store.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_temp_dir.h"

namespace kenning::fuzz {
namespace {

ontology::SqliteStore& Store() {
  static ontology::SqliteStore* store = [] {
    // A clock that counts from a fixed instant, 1 ms a reading: the stored
    // times (and the code that formats them) are the same in every run.
    ontology::SqliteStoreOptions options;
    options.clock = [] {
      static std::atomic<int64_t> now{1'767'225'600'000};  // 2026-01-01T00:00:00Z
      return now++;
    };
    auto opened = ontology::SqliteStore::OpenDataDir(TempDir() / "data", std::move(options));
    Require(opened.ok(), "the store opens");
    return opened->release();
  }();
  return *store;
}

std::string ExportText(ontology::SqliteStore& store) {
  auto exported = store.ExportKnowledge();
  Require(exported.ok(), "imported knowledge exports");
  return ontology::KnowledgeToJson(*exported);
}

}  // namespace
}  // namespace kenning::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kenning;
  auto knowledge =
      ontology::KnowledgeFromJson(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!knowledge.ok()) {
    fuzz::Require(knowledge.status().code() == StatusCode::kInvalidArgument,
                  "a malformed file is InvalidArgument");
    return 0;
  }
  ontology::SqliteStore& store = fuzz::Store();
  const ontology::Actor actor = ontology::LocalOperator();
  if (!store.ImportKnowledge(*knowledge, ontology::ImportMode::kReplace, actor).ok()) return 0;
  const std::string first = fuzz::ExportText(store);
  auto reread = ontology::KnowledgeFromJson(first);
  fuzz::Require(reread.ok(), "an exported file reads back");
  fuzz::Require(store.ImportKnowledge(*reread, ontology::ImportMode::kReplace, actor).ok(),
                "an exported file imports");
  fuzz::Require(fuzz::ExportText(store) == first, "export -> import -> export is stable");
  return 0;
}
