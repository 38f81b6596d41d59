#ifndef KENNING_SEARCH_SMALLEST_H_
#define KENNING_SEARCH_SMALLEST_H_

#include <vector>

#include "search/types.h"

namespace kenning::search {

//! The k smallest of `values` over `candidates` (n indices into `values`;
//! null: every index below n), ordered by value and then by index, so ties
//! at the k-th value go to the lower indices. `order` receives them in
//! ascending index order, except that the indices whose value equals the
//! k-th come last. Returns the k-th value (0 when k or n is 0). Values must
//! be finite.
//!
//! For n of at least 16 k, a strided sample of 256 values gives a bound
//! below which about 2k of the n lie: one branch-free pass keeps those and
//! the selection runs on them (on all n when fewer than k were kept).
float Smallest(const float* values, const Eigen::Index* candidates, Eigen::Index n, Eigen::Index k,
               std::vector<Eigen::Index>* order);

}  // namespace kenning::search

#endif  // KENNING_SEARCH_SMALLEST_H_
