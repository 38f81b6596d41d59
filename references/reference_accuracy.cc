#include "references/reference_accuracy.h"

#include "search/knn.h"

namespace kenning::references {
namespace {

void NormalizeRows(search::Matrix& x) {
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    float n = x.row(i).norm();
    if (n > 0) x.row(i) /= n;
  }
}

}  // namespace

StatusOr<NearestNeighbourAccuracy> EvaluateNearestNeighbour(const ReferenceSet& references,
                                                            const ReferenceSet& heldout,
                                                            bool l2_normalize) {
  if (references.embedder_version != heldout.embedder_version || references.dim != heldout.dim) {
    return InvalidArgumentError("held-out set was embedded by " + heldout.embedder_version +
                                " but the references by " + references.embedder_version +
                                "; embed both with the same embedder");
  }
  std::vector<int> heldout_to_ref;
  for (const auto& e : heldout.environments) {
    int found = -1;
    for (size_t r = 0; r < references.environments.size(); ++r) {
      if (references.environments[r].name == e.name) found = static_cast<int>(r);
    }
    if (found < 0) {
      return InvalidArgumentError("held-out environment '" + e.name +
                                  "' has no reference environment of that name");
    }
    heldout_to_ref.push_back(found);
  }
  search::Matrix base = references.Stacked(), queries = heldout.Stacked();
  if (l2_normalize) {
    NormalizeRows(base);
    NormalizeRows(queries);
  }
  KENNING_ASSIGN_OR_RETURN(search::ExactKnnIndex index,
                           search::ExactKnnIndex::Create(std::move(base)));
  KENNING_ASSIGN_OR_RETURN(search::KnnResult knn, index.Search(queries, search::KnnOptions{}));
  const std::vector<int> ref_env = references.RowEnvironments();
  const std::vector<int> query_env = heldout.RowEnvironments();
  NearestNeighbourAccuracy out;
  for (const auto& e : heldout.environments) out.environments.push_back({e.name, 0, 0});
  for (size_t q = 0; q < query_env.size(); ++q) {
    bool hit =
        ref_env[knn.indices(static_cast<Eigen::Index>(q), 0)] == heldout_to_ref[query_env[q]];
    auto& per = out.environments[query_env[q]];
    ++per.images;
    per.correct += hit;
    ++out.images;
    out.correct += hit;
  }
  return out;
}

}  // namespace kenning::references
