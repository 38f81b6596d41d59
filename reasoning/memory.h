#ifndef KENNING_REASONING_MEMORY_H_
#define KENNING_REASONING_MEMORY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "embeddings/types.h"
#include "reasoning/visual_space.h"

namespace kenning {

//! Where a memory experience came from.
enum class ExperienceSource { kHuman, kPropagated, kImported };

//! One experience as CA-zero uses it.
struct Experience {
  int64_t id = 0;
  bool competent = false;
  ExperienceSource source = ExperienceSource::kHuman;
  Vector raw;  //!< the embedder's vector (d)
};

//! CA-zero's memory H of one skill in a visual space's units: features,
//! squared norms and environment distributions of every experience.
//! Immutable once built; share it between threads. Adding experiences makes
//! a new Memory (see With), leaving readers of the old one undisturbed.
class Memory {
 public:
  Memory() = default;
  //! InvalidArgument when an experience's dimension is not the space's.
  static StatusOr<Memory> Build(const VisualSpace& space, const std::vector<Experience>& items);

  //! A copy with `more` appended (computed against `space`).
  StatusOr<Memory> With(const VisualSpace& space, const std::vector<Experience>& more) const;

  //! A copy with one experience appended whose features `g` and environment
  //! distribution `v` the caller computed already (VisualSpace::Features and
  //! Neighbourhood); `e.raw` may be empty then.
  Memory WithFeatures(const VisualSpace& space, const Experience& e, const Vector& g,
                      const std::vector<double>& v) const;

  size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  const Experience& entry(size_t i) const { return entries_[i]; }
  const Matrix& features() const { return features_; }  //!< n × d
  const Vector& norms() const { return norms_; }        //!< n, squared
  //! n × E, element-wise square roots of each experience's v_e distribution.
  const Matrix& sqrt_relatedness() const { return sqrt_relatedness_; }

 private:
  std::vector<Experience> entries_;
  Matrix features_;
  Vector norms_;
  Matrix sqrt_relatedness_;
};

}  // namespace kenning

#endif  // KENNING_REASONING_MEMORY_H_
