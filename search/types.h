#ifndef KENNING_SEARCH_TYPES_H_
#define KENNING_SEARCH_TYPES_H_

#include <Eigen/Core>

namespace kenning::search {

//! Row-major float matrix: one embedding per row (n × d).
using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
//! One embedding (d).
using Vector = Eigen::VectorXf;
//! A read-only view of rows stored elsewhere (an mmap'ed file, a snapshot).
using MatrixView = Eigen::Map<const Matrix>;

}  // namespace kenning::search

#endif  // KENNING_SEARCH_TYPES_H_
