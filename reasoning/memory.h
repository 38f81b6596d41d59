#ifndef KENNING_REASONING_MEMORY_H_
#define KENNING_REASONING_MEMORY_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "ontology/memory_records.h"
#include "reasoning/visual_space.h"
#include "search/half.h"
#include "search/types.h"

namespace kenning::reasoning {

//! Where a memory experience came from: the store's type, one for both layers.
using ExperienceSource = ontology::ExperienceSource;

//! One experience as CA-zero uses it.
struct Experience {
  int64_t id = 0;
  bool competent = false;
  ExperienceSource source = ExperienceSource::kHuman;
  search::Vector raw;  //!< the embedder's vector (d); not kept by Memory (entry().raw is empty)
};

//! CA-zero's memory H of one skill in a visual space's units: features,
//! squared norms and environment distributions of every experience, and the
//! nearest-experience searches CA-zero needs. Features are kept as IEEE half
//! floats, like the reference images (half the bytes every scan reads and
//! memory holds); distances, norms and bounds all use the rounded values.
//!
//! Immutable once built; share it between threads. Adding experiences makes
//! a new Memory (With, WithFeatures) that shares the old one's storage:
//! experiences sit in append-only chunks, and a Memory is a prefix of them,
//! so appending to the newest Memory copies no rows (amortised O(1) per
//! experience) while readers of older ones see exactly their own prefix.
//! Above MemoryIndexConfig::approximate_above experiences (taken from the
//! space's method) the searches can use HNSW graphs; see MemoryIndexConfig.
//! Adding experiences never builds them (minutes at 10^6 rows): NeedsIndex
//! says when a memory should be indexed, Indexed builds them (off the
//! request path), and WithGraphsOf hands them to a memory that has grown
//! since. Rows outside the graphs are always searched exactly.
class Memory {
 public:
  Memory();
  ~Memory();
  Memory(const Memory&);
  Memory& operator=(const Memory&);
  Memory(Memory&&) noexcept;
  Memory& operator=(Memory&&) noexcept;

  //! InvalidArgument when an experience's dimension is not the space's.
  static StatusOr<Memory> Build(const VisualSpace& space, const std::vector<Experience>& items);
  //! The same for `n` experiences that `item(i)` makes one at a time (a bulk
  //! import that never holds every raw vector at once).
  static StatusOr<Memory> Build(const VisualSpace& space, size_t n,
                                const std::function<Experience(size_t)>& item);

  //! A copy with `more` appended (computed against `space`).
  StatusOr<Memory> With(const VisualSpace& space, const std::vector<Experience>& more) const;

  //! A copy with one experience appended whose features `g` and environment
  //! distribution `v` the caller computed already (VisualSpace::Features and
  //! Neighbourhood); `e.raw` may be empty then.
  Memory WithFeatures(const VisualSpace& space, const Experience& e, const search::Vector& g,
                      const std::vector<double>& v) const;

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const Experience& entry(size_t i) const;
  //! Whether the searches go through HNSW graphs (see MemoryIndexConfig).
  bool approximate() const { return graphs_ != nullptr; }
  //! Rows the graphs cover ([0, indexed_rows()); 0 without graphs).
  size_t indexed_rows() const;
  //! Whether `space`'s MemoryIndexConfig asks for graphs this memory lacks:
  //! more than approximate_above experiences and more than tail_limit of
  //! them outside the graphs.
  bool NeedsIndex(const VisualSpace& space) const;
  //! A copy whose graphs cover every row. Slow (the graph build: ~3 minutes
  //! per 200,000 rows of 1280-d on two cores); reads only rows [0, size()),
  //! so it may run on one thread while another appends to a newer memory.
  //! Unavailable when `cancel` becomes true during the build.
  StatusOr<Memory> Indexed(const VisualSpace& space,
                           const std::atomic<bool>* cancel = nullptr) const;
  //! This memory searching through `indexed`'s graphs, when `indexed` is an
  //! earlier state of it (it grew from `indexed` by With / WithFeatures) and
  //! its graphs cover more rows than ours; otherwise an unchanged copy.
  Memory WithGraphsOf(const Memory& indexed) const;

  struct Match {
    size_t index = 0;
    float squared_distance = 0;  //!< ‖g − h‖², normalised units
  };
  //! The min(k, size()) experiences nearest to features `g`, nearest first,
  //! ties to the lower index. Exact: the rows a distance bound cannot rule
  //! out are scored like a full scan would score them, except a row whose
  //! features are bit-identical to the k rows right before it (a run of
  //! copies: only its first k can be among the nearest). Approximate above
  //! the threshold. `out` is reused (no allocation once it has grown).
  void Nearest(const search::Vector& g, int k, std::vector<Match>* out) const;
  //! Always exact: a full scan (for measuring the approximate search).
  void NearestExact(const search::Vector& g, int k, std::vector<Match>* out) const;

  //! The experience whose environment distribution overlaps most with the
  //! frame's: the largest Bhattacharyya coefficient Σ_e sqrt_v[e]·sqrt(h_e),
  //! `sqrt_v` holding the square roots of the frame's distribution (one per
  //! environment). Not empty. With `competent`, among the experiences with
  //! that label only (coefficient −inf when there is none; above the HNSW
  //! threshold, among the graph's few nearest and the rows outside it).
  struct Overlap {
    size_t index = 0;
    float coefficient = 0;
  };
  Overlap BestOverlap(const float* sqrt_v, const bool* competent = nullptr) const;

  //! How many experiences have this label, and the sum of their environment
  //! distributions (one per environment; empty with an empty memory).
  size_t LabelCount(bool competent) const { return label_count_[competent ? 1 : 0]; }
  const std::vector<double>& LabelMass(bool competent) const {
    return label_mass_[competent ? 1 : 0];
  }

  //! ‖g − h_i‖² as Nearest scores it.
  float SquaredDistance(const search::Vector& g, size_t i) const;

 private:
  struct Chunk;
  struct Graphs;
  struct Query;

  Status Append(const VisualSpace& space, size_t n, const std::function<Experience(size_t)>& item);
  void AppendRow(const Experience& e, const float* g, const std::vector<double>& v,
                 const VisualSpace& space);
  size_t ChunkOf(size_t row) const;
  const search::Half* Row(size_t i) const;
  // Row i's square roots of its environment distribution (environments_).
  void SqrtRelatedness(size_t i, float* out) const;
  float NormOf(size_t i) const;
  void ScanExact(const Query& q, size_t begin, bool filter, size_t k,
                 std::vector<Match>* top) const;
  // out[r] = row offset + r of `chunk` · g for `rows` rows (shared passes for
  // large scans).
  void ChunkDots(const Chunk& chunk, size_t offset, size_t rows, const float* g, float* out) const;

  std::vector<std::shared_ptr<Chunk>> chunks_;
  std::vector<size_t> starts_;  // first row of each chunk
  size_t size_ = 0;
  int dim_ = 0, environments_ = 0, projection_ = 0, bound_width_ = 0;
  std::shared_ptr<const BoundProjection> bound_;
  std::shared_ptr<const Graphs> graphs_;  // over rows [0, graphs_->rows)
  size_t label_count_[2] = {0, 0};        // [competent]
  std::vector<double> label_mass_[2];     // [competent][environment]
  // Concurrent frames' full scans of a chunk share passes. Every Memory
  // grown from one Build shares it (their chunks are mostly the same).
  std::shared_ptr<search::BatchedScan> scan_ = std::make_shared<search::BatchedScan>();
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_MEMORY_H_
