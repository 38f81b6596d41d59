#ifndef KENNING_REFERENCES_REFERENCE_ACCURACY_H_
#define KENNING_REFERENCES_REFERENCE_ACCURACY_H_

#include <string>
#include <vector>

#include "base/status_or.h"
#include "references/reference_set.h"

namespace kenning::references {

//! 1-nearest-neighbour classification of held-out images against a reference
//! set: a sanity check that a visual space separates the environments.
struct NearestNeighbourAccuracy {
  int64_t images = 0;
  int64_t correct = 0;
  double accuracy() const { return images > 0 ? static_cast<double>(correct) / images : 0; }
  struct PerEnvironment {
    std::string name;
    int64_t images = 0, correct = 0;
  };
  std::vector<PerEnvironment> environments;  //!< in held-out order
};

//! Each held-out image takes the environment of its nearest reference image
//! (exact kNN, Euclidean; with `l2_normalize`, every vector is scaled to unit
//! length first, so the ranking is by cosine). Environments are matched by
//! name. InvalidArgument when the embedder versions or dimensions differ or a
//! held-out environment has no reference environment of that name.
StatusOr<NearestNeighbourAccuracy> EvaluateNearestNeighbour(const ReferenceSet& references,
                                                            const ReferenceSet& heldout,
                                                            bool l2_normalize);

}  // namespace kenning::references

#endif  // KENNING_REFERENCES_REFERENCE_ACCURACY_H_
