#include <gtest/gtest.h>

#include <random>

#include "base/paths.h"
#include "references/reference_builder.h"
#include "search/hnsw_index.h"
#include "search/knn.h"
#include "search/knn_index.h"
#include "vision/embedder_factory.h"

namespace kenning::references {
namespace {

// 20 Gaussian clusters in 64-d: realistic structure, unlike uniform noise,
// where every neighbour is nearly equidistant.
search::Matrix Clustered(int rows, int dim, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  search::Matrix centres(20, dim);
  for (int i = 0; i < centres.size(); ++i) centres.data()[i] = 4 * normal(rng);
  search::Matrix x(rows, dim);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < dim; ++c) x(r, c) = centres(r % 20, c) + normal(rng);
  }
  return x;
}

double RecallAt1(const search::KnnResult& approx, const search::KnnResult& exact) {
  int hits = 0;
  for (Eigen::Index i = 0; i < exact.indices.rows(); ++i)
    hits += approx.indices(i, 0) == exact.indices(i, 0);
  return static_cast<double>(hits) / static_cast<double>(exact.indices.rows());
}

// A threaded build inserts in a racy order, so its graph and recall vary
// from run to run; built on one thread (and the graph's fixed seed), they
// are the same every time.
search::HnswOptions SingleThreaded() {
  search::HnswOptions options;
  options.threads = 1;
  return options;
}

TEST(KnnHnswTest, RecallAt1OnClusteredData) {
  search::Matrix base = Clustered(4000, 64, 1), queries = Clustered(300, 64, 2);
  auto hnsw = search::HnswIndex::Build(base, SingleThreaded());
  ASSERT_TRUE(hnsw.ok()) << hnsw.status().ToString();
  search::KnnResult approx = *(*hnsw)->Search(queries, 1);
  search::KnnOptions options;
  search::KnnResult exact = *search::ExactKnnIndex::Create(base)->Search(queries, options);
  double recall = RecallAt1(approx, exact);
  RecordProperty("recall_at_1", std::to_string(recall));
  EXPECT_GE(recall, 0.95) << "recall@1 " << recall;
}

TEST(KnnHnswTest, SelfExclusionDropsOwnRow) {
  search::Matrix base = Clustered(500, 16, 3);
  search::KnnResult r = *(*search::HnswIndex::Build(base))->Search(base, 2, true);
  for (int i = 0; i < 500; ++i) {
    EXPECT_NE(r.indices(i, 0), i);
    EXPECT_NE(r.indices(i, 1), i);
    EXPECT_LE(r.squared_distances(i, 0), r.squared_distances(i, 1));
  }
}

TEST(KnnHnswTest, KnnIndexSwitchesToApproximateAboveThreshold) {
  search::Matrix base = Clustered(300, 8, 4);
  search::KnnIndexOptions options;
  options.hnsw = SingleThreaded();
  options.approximate_above = 299;
  auto approximate = search::KnnIndex::Create(base, options);
  ASSERT_TRUE(approximate.ok());
  EXPECT_TRUE((*approximate)->approximate());
  options.approximate_above = 300;
  auto exact = search::KnnIndex::Create(base, options);
  EXPECT_FALSE((*exact)->approximate());
  search::KnnResult a = *(*approximate)->Search(base.topRows(50), 1);
  search::KnnResult e = *(*exact)->Search(base.topRows(50), 1);
  EXPECT_GE(RecallAt1(a, e), 0.95);
}

TEST(KnnHnswTest, Errors) {
  EXPECT_EQ(search::HnswIndex::Build(search::Matrix(0, 3)).status().code(),
            StatusCode::kInvalidArgument);
  auto index = search::HnswIndex::Build(Clustered(50, 4, 5));
  EXPECT_EQ((*index)->Search(search::Matrix::Zero(1, 5), 1).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ((*index)->Search(search::Matrix::Zero(1, 4), 0).status().code(),
            StatusCode::kInvalidArgument);
}

// Real embeddings: MobileNetV2 of 10 scene15 train images per class (150) as
// the base, 4 test images per class (60) as queries (kept small: ~200 CNN
// forward passes). The full-size recall is measured in bench/knn_bench.cc.
TEST(KnnHnswTest, RecallAt1OnScene15MobileNetV2) {
  auto train = FindSharedData("datasets/scene15/train");
  auto test = FindSharedData("datasets/scene15/test");
  if (!train || !test || !FindSharedData("models/mobilenetv2-12-int8.onnx")) {
    GTEST_SKIP() << "needs scene15 and the MobileNetV2 model under " << SharedDataPath();
  }
  auto embedder = vision::MakeEmbedder("mobilenetv2");
  ASSERT_TRUE(embedder.ok()) << embedder.status().ToString();
  ReferenceBuildOptions options;
  options.progress = false;
  options.max_per_environment = 10;
  search::Matrix base = BuildReferenceSet(*train, **embedder, options)->Stacked();
  options.max_per_environment = 4;
  search::Matrix queries = BuildReferenceSet(*test, **embedder, options)->Stacked();
  ASSERT_EQ(base.rows(), 150);
  search::KnnResult approx =
      *(*search::HnswIndex::Build(base, SingleThreaded()))->Search(queries, 1);
  search::KnnOptions knn;
  search::KnnResult exact = *search::ExactKnnIndex::Create(base)->Search(queries, knn);
  double recall = RecallAt1(approx, exact);
  RecordProperty("recall_at_1", std::to_string(recall));
  EXPECT_GE(recall, 0.95) << "recall@1 " << recall;
}

}  // namespace
}  // namespace kenning::references
