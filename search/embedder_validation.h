#ifndef KENNING_SEARCH_EMBEDDER_VALIDATION_H_
#define KENNING_SEARCH_EMBEDDER_VALIDATION_H_

#include <span>

#include "base/status_or.h"
#include "search/types.h"

namespace kenning::search {

//! Checks a robot-supplied embedding (computed by the robot's own CNN) before
//! it is used as-is: exactly `expected_dim` values, every one finite.
//! InvalidArgument messages say "expected 1280 values, got 512" or "value at
//! index 17 is NaN" so the caller can fix its request.
Status ValidateEmbedding(std::span<const float> values, int expected_dim);

//! The same checks for values parsed as double (JSON numbers); a value outside
//! the float range is rejected with its index. Returns the float vector.
StatusOr<Vector> SuppliedEmbedding(std::span<const double> values, int expected_dim);

}  // namespace kenning::search

#endif  // KENNING_SEARCH_EMBEDDER_VALIDATION_H_
