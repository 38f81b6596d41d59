// `kenning serve` (the built binary) given a missing or damaged vector file,
// embedder config, ONNX model or reference set: one line on stderr naming
// the file and the fix, a non-zero exit, and the store left as it was (its
// bytes unchanged; a data folder that did not exist is not created).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "ontology/sqlite_store.h"
#include "tests/kenning_binary.h"
#include "tests/ontology/temp_dir.h"
#include "tests/server/http_client.h"
#include "tests/server/serve_process.h"
#include "vision/gist_embedder.h"

namespace kenning::testing {
namespace {

namespace fs = std::filesystem;

std::string Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// A copy of `from` cut to half its size.
fs::path Truncated(const fs::path& from, const fs::path& to) {
  const std::string bytes = Bytes(from);
  WriteBytes(to, bytes.substr(0, bytes.size() / 2));
  return to;
}

class ServeStartupTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(KenningBinary())) GTEST_SKIP() << "build the kenning executable first";
    const fs::path d = dir_.path();
    WriteBytes(d / "refs.csv", "1,0,0,0\n0.9,0.1,0,0\n0,0,0,1\n0,0.1,0,0.9\n");
    WriteBytes(d / "labels.txt", "forest\nforest\nroom\nroom\n");
    refs_ = d / "refs.knref";
    ASSERT_EQ(RunKenning("references import " + (d / "refs.csv").string() + " --labels " +
                         (d / "labels.txt").string() + " -o " + refs_.string() +
                         " --embedder-name gist --embedder-version '" +
                         vision::GistEmbedder().version() + "'")
                  .exit_code,
              0);
    vectors_ = d / "words.kvec";
    ASSERT_EQ(RunKenning("vectors import " KENNING_TEST_DATA "/vectors/small.glove.txt -o " +
                         vectors_.string())
                  .exit_code,
              0);
    data_ = d / "data";
    ASSERT_EQ(
        RunKenning("token create --data " + data_.string() + " --role admin --name root").exit_code,
        0);
    store_bytes_ = Bytes(data_ / "kenning.db");
    ASSERT_FALSE(store_bytes_.empty());
  }

  struct Flags {
    std::string vectors, embedder = "gist", references;
  };
  Flags Good() const { return {vectors_.string(), "gist", refs_.string()}; }

  static std::vector<std::string> Args(const Flags& f, const fs::path& data) {
    return {"--data",     data.string(), "--vectors",    f.vectors,
            "--embedder", f.embedder,    "--references", f.references};
  }

  //! Serves with `flags` on the existing store and on a fresh data folder:
  //! both must fail with one line naming `file` and saying `fix`.
  void ExpectRefused(const Flags& flags, const fs::path& file, const std::string& fix) {
    for (const fs::path& data : {data_, dir_.path() / "fresh"}) {
      SCOPED_TRACE(data.string());
      ServeProcess serve;
      ASSERT_FALSE(serve.Start(Args(flags, data), dir_.path() / "serve.log"))
          << "served with " << file;
      EXPECT_GT(serve.exit_code(), 0);
      const std::string log = serve.Log();
      EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
      EXPECT_EQ(log.rfind("kenning: ", 0), 0u) << log;
      EXPECT_NE(log.find(file.string()), std::string::npos) << log;
      EXPECT_NE(log.find(fix), std::string::npos) << log;
    }
    EXPECT_EQ(Bytes(data_ / "kenning.db"), store_bytes_) << "the store was modified";
    EXPECT_FALSE(fs::exists(data_ / "kenning.db-wal"));
    EXPECT_FALSE(fs::exists(dir_.path() / "fresh")) << "a data folder was created";
  }

  ontology::TempDir dir_;
  fs::path refs_, vectors_, data_;
  std::string store_bytes_;
};

// The control: with the good files the same command serves, so each case
// below fails because of its one bad file.
TEST_F(ServeStartupTest, GoodFilesServe) {
  ServeProcess serve;
  ASSERT_TRUE(serve.Start(Args(Good(), data_), dir_.path() / "serve.log")) << serve.Log();
  EXPECT_EQ(serve.Terminate(), 0) << serve.Log();
}

// --method takes a variant as kenning eval names it: the default before its
// calibration serves, and every answer names the variant; a variant with an
// unknown setting is refused, naming --method and the setting.
TEST_F(ServeStartupTest, AMethodVariantServesAndIsNamed) {
  KenningResult robot =
      RunKenning("token create --data " + data_.string() + " --role robot --name r1");
  ASSERT_EQ(robot.exit_code, 0) << robot.out;
  std::string token = robot.out;
  token.erase(token.find_last_not_of(" \n") + 1);
  const std::string variant = "default/calibrated=0/weight=1";
  std::vector<std::string> args = Args(Good(), data_);
  args.insert(args.end(), {"--method", variant});
  ServeProcess serve;
  ASSERT_TRUE(serve.Start(args, dir_.path() / "serve.log")) << serve.Log();
  HttpResult a =
      HttpClient(serve.port())
          .Post("/v1/assess", {{"robot", "r1"}, {"embedding", {1.0, 0.0, 0.0, 0.0}}}, token);
  ASSERT_EQ(a.status, 200) << a.body;
  EXPECT_EQ(a.json()["method"], variant);
  const std::string calibration = a.json()["versions"]["calibration"];
  EXPECT_NE(calibration.find("continue_weight=1"), std::string::npos) << calibration;
  EXPECT_EQ(calibration.find("known=calibrated"), std::string::npos) << calibration;
  EXPECT_EQ(serve.Terminate(), 0) << serve.Log();

  args = Args(Good(), data_);
  args.insert(args.end(), {"--method", "default/colour=3"});
  ServeProcess refused;
  ASSERT_FALSE(refused.Start(args, dir_.path() / "refused.log"));
  const std::string log = refused.Log();
  EXPECT_NE(log.find("--method"), std::string::npos) << log;
  EXPECT_NE(log.find("unknown setting 'colour'"), std::string::npos) << log;
}

// The first start seeds the default knowledge graph (author kenning) and
// marks the store; a seeded edge an expert deletes stays deleted across a
// restart.
TEST_F(ServeStartupTest, AFreshStoreIsSeededOnceWithTheDefaultGraph) {
  auto direct_edge = [](const ontology::KnowledgeGraph& g, int64_t from, int64_t to) {
    for (const ontology::Relation& r : g.relations()) {
      if (r.from == from && r.to == to && r.type == ontology::RelationType::kIsA) return r.id;
    }
    return int64_t{0};
  };
  {
    ServeProcess serve;
    ASSERT_TRUE(serve.Start(Args(Good(), data_), dir_.path() / "serve.log")) << serve.Log();
    EXPECT_NE(serve.Log().find("seeded the default knowledge graph"), std::string::npos)
        << serve.Log();
    EXPECT_EQ(serve.Terminate(), 0) << serve.Log();
  }
  int64_t forest = 0, nature = 0;
  {
    auto store = ontology::SqliteStore::OpenDataDir(data_);
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    auto graph = (*store)->LoadGraph();
    ASSERT_TRUE(graph.ok());
    ASSERT_NE(graph->Find("nature"), nullptr);
    ASSERT_NE(graph->Find("forest"), nullptr);  // the reference environment
    forest = graph->Find("forest")->id;
    nature = graph->Find("nature")->id;
    EXPECT_EQ(graph->Find("nature")->created_by, "kenning");
    const int64_t edge = direct_edge(*graph, forest, nature);
    ASSERT_NE(edge, 0);
    ASSERT_TRUE((*store)->DeleteRelation(edge, {"alice", "expert"}).ok());
  }
  {
    ServeProcess serve;
    ASSERT_TRUE(serve.Start(Args(Good(), data_), dir_.path() / "serve2.log")) << serve.Log();
    EXPECT_EQ(serve.Log().find("seeded the default knowledge graph"), std::string::npos)
        << serve.Log();
    EXPECT_EQ(serve.Terminate(), 0) << serve.Log();
  }
  auto store = ontology::SqliteStore::OpenDataDir(data_);
  ASSERT_TRUE(store.ok());
  auto graph = (*store)->LoadGraph();
  ASSERT_TRUE(graph.ok());
  EXPECT_EQ(direct_edge(*graph, forest, nature), 0);
}

TEST_F(ServeStartupTest, MissingOrDamagedVectorFile) {
  Flags f = Good();
  f.vectors = (dir_.path() / "none.kvec").string();
  ExpectRefused(f, f.vectors, "scripts/setup installs the default vectors");
  f.vectors = Truncated(vectors_, dir_.path() / "half.kvec").string();
  ExpectRefused(f, f.vectors, "scripts/setup installs the default vectors");
}

TEST_F(ServeStartupTest, MissingOrDamagedEmbedderConfig) {
  Flags f = Good();
  f.embedder = (dir_.path() / "none.json").string();
  ExpectRefused(f, f.embedder, "check the path");
  WriteBytes(dir_.path() / "bad.json", "{\"name\": \"mine\", ");
  f.embedder = (dir_.path() / "bad.json").string();
  ExpectRefused(f, f.embedder, "not valid JSON");
}

TEST_F(ServeStartupTest, MissingOrDamagedModelFile) {
  Flags f = Good();
  const fs::path config = dir_.path() / "embedder.json";
  f.embedder = config.string();
  auto config_for = [&](const fs::path& model) {
    WriteBytes(config, "{\"name\": \"mine\", \"model\": \"" + model.string() +
                           "\", \"embedding_layer\": \"output\", \"dim\": 4}");
  };
  config_for(dir_.path() / "none.onnx");
  ExpectRefused(f, dir_.path() / "none.onnx", "does not exist");
  WriteBytes(dir_.path() / "bad.onnx", std::string(4096, '\x07'));
  config_for(dir_.path() / "bad.onnx");
  ExpectRefused(f, dir_.path() / "bad.onnx", "re-download");
}

TEST_F(ServeStartupTest, MissingOrDamagedReferenceSet) {
  Flags f = Good();
  f.references = (dir_.path() / "none.knref").string();
  ExpectRefused(f, f.references, "neither a reference file nor an image folder");
  f.references = Truncated(refs_, dir_.path() / "half.knref").string();
  ExpectRefused(f, f.references, "rebuild it");
  WriteBytes(dir_.path() / "junk.knref", "not a reference set");
  f.references = (dir_.path() / "junk.knref").string();
  ExpectRefused(f, f.references, "rebuild it");
}

}  // namespace
}  // namespace kenning::testing
