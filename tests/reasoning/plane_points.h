#ifndef KENNING_TESTS_REASONING_PLANE_POINTS_H_
#define KENNING_TESTS_REASONING_PLANE_POINTS_H_

#include <initializer_list>
#include <utility>

#include "search/types.h"

namespace kenning::testing {

//! Points of the plane as the rows of a matrix (reference images of a toy
//! environment).
inline search::Matrix Rows(std::initializer_list<std::pair<float, float>> points) {
  search::Matrix m(static_cast<Eigen::Index>(points.size()), 2);
  Eigen::Index i = 0;
  for (auto [x, y] : points) {
    m(i, 0) = x;
    m(i, 1) = y;
    ++i;
  }
  return m;
}

//! One point of the plane (a frame's embedding).
inline search::Vector V2(float x, float y) { return (search::Vector(2) << x, y).finished(); }

}  // namespace kenning::testing

#endif  // KENNING_TESTS_REASONING_PLANE_POINTS_H_
