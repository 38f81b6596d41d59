#include "reasoning/memory.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#include "search/dot_product.h"
#include "search/hnsw_index.h"
#include "search/weighted_rows.h"

namespace kenning::reasoning {
namespace {

constexpr size_t kMinChunkRows = 16, kMaxChunkRows = 8192;
// Below this many rows a full scan is as fast as the bounded one.
constexpr size_t kFilterFrom = 512;
// Chunks of at least this many rows are scanned whole through the shared
// passes (BatchedScan) when the bound rules out fewer than 3 in 4 of their
// rows: for smaller chunks the pass's bookkeeping costs more than it saves.
constexpr size_t kSharedFrom = 128;
// Bulk appends compute features and neighbourhoods this many rows at a time.
constexpr size_t kBatchRows = 4096;
// Rows whose distance lower bound exceeds the k-th best distance by more than
// this share of ‖g‖² + ‖h‖² are skipped. Float rounding of a 1280-term dot
// product is below 1e-4 of that even in the worst case.
constexpr float kBoundSlack = 1e-3f;

using Match = Memory::Match;

// Row i of a scan of rows [begin, size) with `copies` rows bit-identical to
// it right before it: with k of them in the scan it is no nearer than any of
// them and comes after them, so never among the k nearest.
bool Outranked(uint32_t copies, size_t i, size_t begin, size_t k) {
  return copies >= k && i >= begin + k;
}

bool Before(const Match& a, const Match& b) {
  return a.squared_distance < b.squared_distance ||
         (a.squared_distance == b.squared_distance && a.index < b.index);
}

// Keeps `top` the k best matches, ascending.
void Offer(std::vector<Match>& top, size_t k, Match m) {
  if (top.size() == k) {
    if (!Before(m, top.back())) return;
    top.pop_back();
  }
  top.insert(std::upper_bound(top.begin(), top.end(), m, Before), m);
}

float Worst(const std::vector<Match>& top, size_t k) {
  return top.size() < k ? std::numeric_limits<float>::infinity() : top.back().squared_distance;
}

}  // namespace

//! Append-only rows. A Memory reads rows [0, its own count) only; `used` is
//! the count of the newest Memory that appended here, so a writer can tell
//! whether it holds the tip (append in place) or a branch (copy first).
struct Memory::Chunk {
  Chunk(size_t rows, int dim, int environments, int bound_width)
      : capacity(rows),
        features(rows * static_cast<size_t>(dim)),
        norms(rows),
        projected(rows * static_cast<size_t>(bound_width)),
        sqrt_relatedness(rows * static_cast<size_t>(environments)),
        repeats(rows),
        entries(rows) {}

  size_t capacity;
  std::vector<search::Half> features;   // capacity × dim, the features rounded to half
  std::vector<float> norms;             // squared
  std::vector<float> projected;         // capacity × bound width: P(h − μ), the rest, zeros
  std::vector<float> sqrt_relatedness;  // environments × capacity: one row per environment
  // How many rows right before this one have bit-identical features (0: the
  // row differs from the one before it). A run of copies is a robot standing
  // still in a scene that does not change (a simulator's camera, a frame sent
  // again): the scans score the first k of a run and skip the rest.
  std::vector<uint32_t> repeats;
  std::vector<Experience> entries;  // raw vectors dropped
  std::atomic<size_t> used{0};
};

struct Memory::Graphs {
  size_t rows = 0;
  std::unique_ptr<search::HnswIndex> features;  // over the feature rows
  std::unique_ptr<search::HnswIndex> overlap;  // over sqrt_relatedness rows (unit vectors), or null
};

//! A frame prepared for the scans.
struct Memory::Query {
  const float* g = nullptr;
  float gg = 0;
  const float* projected = nullptr;  // bound width: P(g − μ), the rest, zeros
};

Memory::Memory() = default;
Memory::~Memory() = default;
Memory::Memory(const Memory&) = default;
Memory& Memory::operator=(const Memory&) = default;
Memory::Memory(Memory&&) noexcept = default;
Memory& Memory::operator=(Memory&&) noexcept = default;

StatusOr<Memory> Memory::Build(const VisualSpace& space, const std::vector<Experience>& items) {
  return Memory().With(space, items);
}

StatusOr<Memory> Memory::Build(const VisualSpace& space, size_t n,
                               const std::function<Experience(size_t)>& item) {
  Memory out;
  KENNING_RETURN_IF_ERROR(out.Append(space, n, item));
  return out;
}

StatusOr<Memory> Memory::With(const VisualSpace& space, const std::vector<Experience>& more) const {
  Memory out(*this);
  KENNING_RETURN_IF_ERROR(
      out.Append(space, more.size(), [&](size_t i) -> Experience { return more[i]; }));
  return out;
}

Memory Memory::WithFeatures(const VisualSpace& space, const Experience& e, const search::Vector& g,
                            const std::vector<double>& v) const {
  Memory out(*this);
  out.AppendRow(e, g.data(), v, space);
  return out;
}

Status Memory::Append(const VisualSpace& space, size_t n,
                      const std::function<Experience(size_t)>& item) {
  const Eigen::Index d = space.dim();
  for (size_t start = 0; start < n; start += kBatchRows) {
    const size_t rows = std::min(kBatchRows, n - start);
    std::vector<Experience> block;
    block.reserve(rows);
    search::Matrix raw(static_cast<Eigen::Index>(rows), d);
    for (size_t r = 0; r < rows; ++r) {
      block.push_back(item(start + r));
      const Experience& e = block.back();
      if (e.raw.size() != d) {
        return InvalidArgumentError("memory experience " + std::to_string(e.id) +
                                    " has dimension " + std::to_string(e.raw.size()) +
                                    ", the visual space has " + std::to_string(d));
      }
      raw.row(static_cast<Eigen::Index>(r)) = e.raw.transpose();
      block.back().raw = search::Vector();
    }
    search::Matrix g = space.Features(raw);
    raw = search::Matrix();
    std::vector<std::vector<double>> v;
    if (rows >= 64) {
      v = space.Neighbourhoods(g);
    } else {
      for (size_t r = 0; r < rows; ++r) {
        v.push_back(space.Neighbourhood(g.row(static_cast<Eigen::Index>(r)).transpose()));
      }
    }
    for (size_t r = 0; r < rows; ++r) {
      AppendRow(block[r], g.row(static_cast<Eigen::Index>(r)).data(), v[r], space);
    }
  }
  return Status::Ok();
}

void Memory::AppendRow(const Experience& e, const float* g, const std::vector<double>& v,
                       const VisualSpace& space) {
  if (size_ == 0) {
    dim_ = space.dim();
    environments_ = static_cast<int>(space.environment_count());
    bound_ = space.projection();
    projection_ = bound_ ? bound_->dim() : 0;
    bound_width_ = projection_ > 0 ? (projection_ + 1 + 7) / 8 * 8 : 0;
    for (std::vector<double>& mass : label_mass_)
      mass.assign(static_cast<size_t>(environments_), 0.0);
  }
  const int label = e.competent ? 1 : 0;
  label_count_[label] += 1;
  for (size_t k = 0; k < v.size() && k < label_mass_[label].size(); ++k) {
    label_mass_[label][k] += v[k];
  }
  size_t slot = chunks_.empty() ? 0 : size_ - starts_.back();
  bool placed = false;
  if (!chunks_.empty() && slot < chunks_.back()->capacity) {
    Chunk& tip = *chunks_.back();
    size_t expected = slot;
    if (!tip.used.compare_exchange_strong(expected, slot + 1)) {
      // Another Memory appended beyond our prefix: continue on a copy of it.
      auto copy = std::make_shared<Chunk>(tip.capacity, dim_, environments_, bound_width_);
      auto take = [slot](const auto& from, auto& to, size_t width) {
        std::copy_n(from.begin(), slot * width, to.begin());
      };
      take(tip.features, copy->features, static_cast<size_t>(dim_));
      take(tip.norms, copy->norms, 1);
      take(tip.projected, copy->projected, static_cast<size_t>(bound_width_));
      for (int e = 0; e < environments_; ++e) {
        const size_t row = static_cast<size_t>(e) * tip.capacity;
        std::copy_n(tip.sqrt_relatedness.begin() + row, slot, copy->sqrt_relatedness.begin() + row);
      }
      take(tip.repeats, copy->repeats, 1);
      std::copy_n(tip.entries.begin(), slot, copy->entries.begin());
      copy->used = slot + 1;
      chunks_.back() = std::move(copy);
    }
    placed = true;
  }
  if (!placed) {
    const size_t rows = std::clamp(size_, kMinChunkRows, kMaxChunkRows);
    chunks_.push_back(std::make_shared<Chunk>(rows, dim_, environments_, bound_width_));
    chunks_.back()->used = 1;
    starts_.push_back(size_);
    slot = 0;
  }
  Chunk& c = *chunks_.back();
  // The row as every scan sees it: rounded to half, its norm and bound
  // projection taken from the rounded values.
  search::Half* h = c.features.data() + slot * static_cast<size_t>(dim_);
  search::ToHalf(g, dim_, h);
  thread_local search::Vector f;
  f.resize(dim_);
  search::ToFloat(h, dim_, f.data());
  c.norms[slot] = f.squaredNorm();
  c.repeats[slot] = 0;
  if (size_ > 0) {
    const size_t before = ChunkOf(size_ - 1);
    const size_t r = size_ - 1 - starts_[before];
    const Chunk& b = *chunks_[before];
    if (std::memcmp(b.features.data() + r * static_cast<size_t>(dim_), h,
                    static_cast<size_t>(dim_) * sizeof(search::Half)) == 0) {
      c.repeats[slot] = b.repeats[r] == UINT32_MAX ? UINT32_MAX : b.repeats[r] + 1;
    }
  }
  if (projection_ > 0) {
    float* p = c.projected.data() + slot * static_cast<size_t>(bound_width_);
    p[projection_] = bound_->Project(f.data(), p);
  }
  for (int k = 0; k < environments_; ++k) {
    c.sqrt_relatedness[static_cast<size_t>(k) * c.capacity + slot] =
        k < static_cast<int>(v.size()) ? static_cast<float>(std::sqrt(v[static_cast<size_t>(k)]))
                                       : 0.0f;
  }
  c.entries[slot] = Experience{e.id, e.competent, e.source, search::Vector()};
  ++size_;
}

size_t Memory::indexed_rows() const { return graphs_ ? graphs_->rows : 0; }

bool Memory::NeedsIndex(const VisualSpace& space) const {
  const MemoryIndexConfig& config = space.method().memory_index;
  return static_cast<int64_t>(size_) > config.approximate_above &&
         static_cast<int64_t>(size_ - indexed_rows()) > config.tail_limit;
}

StatusOr<Memory> Memory::Indexed(const VisualSpace& space, const std::atomic<bool>* cancel) const {
  if (size_ == 0) return *this;
  const MemoryIndexConfig& config = space.method().memory_index;
  search::HnswOptions options;
  options.m = config.m;
  options.ef_construction = config.ef_construction;
  options.ef_search = config.ef_search;
  options.threads = config.build_threads;
  options.cancel = cancel;
  auto graphs = std::make_shared<Graphs>();
  graphs->rows = size_;
  const int64_t n = static_cast<int64_t>(size_);
  auto widened = [&](int64_t i) {  // the graph copies each row it is given
    thread_local std::vector<float> row;
    row.resize(static_cast<size_t>(dim_));
    search::ToFloat(Row(static_cast<size_t>(i)), dim_, row.data());
    return static_cast<const float*>(row.data());
  };
  KENNING_ASSIGN_OR_RETURN(graphs->features, search::HnswIndex::Build(n, dim_, widened, options));
  if (space.method().known == KnownMeasure::kEnvironmentOverlap && environments_ > 0) {
    auto row = [&](int64_t i) {  // gathered: the graph copies it too
      thread_local std::vector<float> gathered;
      gathered.resize(static_cast<size_t>(environments_));
      SqrtRelatedness(static_cast<size_t>(i), gathered.data());
      return static_cast<const float*>(gathered.data());
    };
    KENNING_ASSIGN_OR_RETURN(graphs->overlap,
                             search::HnswIndex::Build(n, environments_, row, options));
  }
  Memory out(*this);
  out.graphs_ = std::move(graphs);
  return out;
}

Memory Memory::WithGraphsOf(const Memory& indexed) const {
  Memory out(*this);
  if (indexed.indexed_rows() <= indexed_rows() || indexed.size_ > size_ ||
      indexed.chunks_.size() > chunks_.size()) {
    return out;
  }
  // Grown from `indexed`: the same chunks hold its rows (an append to an
  // older memory copies the tip chunk, so a branch fails this test).
  for (size_t c = 0; c < indexed.chunks_.size(); ++c) {
    if (chunks_[c] != indexed.chunks_[c]) return out;
  }
  out.graphs_ = indexed.graphs_;
  return out;
}

size_t Memory::ChunkOf(size_t i) const {
  return static_cast<size_t>(std::upper_bound(starts_.begin(), starts_.end(), i) - starts_.begin() -
                             1);
}

const Experience& Memory::entry(size_t i) const {
  const size_t c = ChunkOf(i);
  return chunks_[c]->entries[i - starts_[c]];
}

float Memory::NormOf(size_t i) const {
  const size_t c = ChunkOf(i);
  return chunks_[c]->norms[i - starts_[c]];
}

const search::Half* Memory::Row(size_t i) const {
  const size_t c = ChunkOf(i);
  return chunks_[c]->features.data() + (i - starts_[c]) * static_cast<size_t>(dim_);
}

void Memory::SqrtRelatedness(size_t i, float* out) const {
  const size_t c = ChunkOf(i);
  const Chunk& chunk = *chunks_[c];
  for (int e = 0; e < environments_; ++e) {
    out[e] = chunk.sqrt_relatedness[static_cast<size_t>(e) * chunk.capacity + (i - starts_[c])];
  }
}

float Memory::SquaredDistance(const search::Vector& g, size_t i) const {
  const size_t c = ChunkOf(i);
  const size_t r = i - starts_[c];
  const Chunk& chunk = *chunks_[c];
  const float dot =
      search::DotProduct(chunk.features.data() + r * static_cast<size_t>(dim_), g.data(), dim_);
  return std::max(0.0f, chunk.norms[r] - 2.0f * dot + g.squaredNorm());
}

void Memory::ScanExact(const Query& q, size_t begin, bool filter, size_t k,
                       std::vector<Match>* top) const {
  thread_local std::vector<float> scratch;
  if (!filter) {
    // Every row scored, but for the copies: the runs between them in one
    // product each (a memory of distinct rows is one run per chunk).
    for (size_t c = 0; c < chunks_.size(); ++c) {
      const size_t first = std::max(begin, starts_[c]);
      const size_t end = std::min(size_, starts_[c] + chunks_[c]->capacity);
      const Chunk& chunk = *chunks_[c];
      auto copy = [&](size_t i) { return Outranked(chunk.repeats[i - starts_[c]], i, begin, k); };
      for (size_t from = first; from < end;) {
        if (copy(from)) {
          ++from;
          continue;
        }
        size_t to = from + 1;
        while (to < end && !copy(to)) ++to;
        const size_t offset = from - starts_[c], rows = to - from;
        scratch.resize(rows);
        ChunkDots(chunk, offset, rows, q.g, scratch.data());
        for (size_t r = 0; r < rows; ++r) {
          const float d2 = std::max(0.0f, chunk.norms[offset + r] - 2.0f * scratch[r] + q.gg);
          Offer(*top, k, {from + r, d2});
        }
        from = to;
      }
    }
    return;
  }
  // Lower bounds from the projection (BoundProjection), then exact scores
  // for the rows with the k smallest bounds (a first threshold), then for
  // every row whose bound does not exceed the k-th best distance so far.
  scratch.resize(size_ - begin);
  thread_local std::vector<Match> seeds;
  seeds.clear();
  for (size_t c = 0; c < chunks_.size(); ++c) {
    const size_t first = std::max(begin, starts_[c]);
    const size_t end = std::min(size_, starts_[c] + chunks_[c]->capacity);
    if (first >= end) continue;
    const Chunk& chunk = *chunks_[c];
    const size_t offset = first - starts_[c];
    float* lb = scratch.data() + (first - begin);
    search::SquaredDistances(chunk.projected.data() + offset * static_cast<size_t>(bound_width_),
                             static_cast<int64_t>(end - first), bound_width_, q.projected, lb);
    for (size_t r = 0; r < end - first; ++r) {
      if (Outranked(chunk.repeats[offset + r], first + r, begin, k)) {
        lb[r] = std::numeric_limits<float>::infinity();
        continue;
      }
      lb[r] -= kBoundSlack * (q.gg + chunk.norms[offset + r]);
      if (lb[r] < Worst(seeds, k)) Offer(seeds, k, {first + r, lb[r]});
    }
  }
  const Eigen::Map<const search::Vector> g(q.g, dim_);
  for (const Match& s : seeds) {
    Offer(*top, k, {s.index, SquaredDistance(g, s.index)});
    scratch[s.index - begin] = std::numeric_limits<float>::infinity();
  }
  constexpr size_t kGroup = 16;
  const search::Half* rows[kGroup];
  size_t index[kGroup];
  float dots[kGroup];
  size_t pending = 0;
  auto flush = [&] {
    search::DotProductsOfRows(rows, static_cast<int64_t>(pending), dim_, q.g, dots);
    for (size_t j = 0; j < pending; ++j) {
      Offer(*top, k, {index[j], std::max(0.0f, NormOf(index[j]) - 2.0f * dots[j] + q.gg)});
    }
    pending = 0;
  };
  thread_local std::vector<float> whole;
  for (size_t c = 0; c < chunks_.size(); ++c) {
    const size_t first = std::max(begin, starts_[c]);
    const size_t end = std::min(size_, starts_[c] + chunks_[c]->capacity);
    const Chunk& chunk = *chunks_[c];
    if (end >= first + kSharedFrom) {
      // Many near-duplicate experiences (a robot standing still) leave the
      // bound little to rule out; then one shared pass over the chunk is
      // cheaper than scoring the open rows one group at a time.
      const float worst = Worst(*top, k);
      size_t open = 0;
      for (size_t i = first; i < end; ++i) open += scratch[i - begin] <= worst;
      if (4 * open > end - first) {
        whole.resize(end - first);
        ChunkDots(chunk, first - starts_[c], end - first, q.g, whole.data());
        for (size_t i = first; i < end; ++i) {
          if (scratch[i - begin] > Worst(*top, k)) continue;  // ruled out, or a seed
          const float dot = whole[i - first];
          Offer(*top, k, {i, std::max(0.0f, chunk.norms[i - starts_[c]] - 2.0f * dot + q.gg)});
        }
        continue;
      }
    }
    for (size_t i = first; i < end; ++i) {
      if (scratch[i - begin] > Worst(*top, k)) continue;
      rows[pending] = chunk.features.data() + (i - starts_[c]) * static_cast<size_t>(dim_);
      index[pending++] = i;
      if (pending == kGroup) flush();
    }
  }
  if (pending > 0) flush();
}

void Memory::ChunkDots(const Chunk& chunk, size_t offset, size_t rows, const float* g,
                       float* out) const {
  const search::Half* a = chunk.features.data() + offset * static_cast<size_t>(dim_);
  if (rows >= kSharedFrom) {
    scan_->DotProducts(a, static_cast<int64_t>(rows), dim_, g, out);
  } else {
    search::DotProducts(a, static_cast<int64_t>(rows), dim_, g, out);
  }
}

void Memory::Nearest(const search::Vector& g, int k, std::vector<Match>* out) const {
  out->clear();
  if (size_ == 0 || k < 1) return;
  const size_t want = std::min(static_cast<size_t>(k), size_);
  out->reserve(want);
  size_t begin = 0;
  if (graphs_) {
    search::Neighbours nb = graphs_->features->SearchOne(g.data(), static_cast<int>(want));
    for (int i : nb.indices) {
      const size_t index = static_cast<size_t>(i);
      Offer(*out, want, {index, SquaredDistance(g, index)});
    }
    begin = graphs_->rows;
  }
  if (begin == size_) return;
  Query q;
  q.g = g.data();
  q.gg = g.squaredNorm();
  const bool filter = projection_ > 0 && size_ - begin >= kFilterFrom;
  thread_local std::vector<float> projected;
  if (filter) {
    projected.assign(static_cast<size_t>(bound_width_), 0.0f);
    projected[static_cast<size_t>(projection_)] = bound_->Project(g.data(), projected.data());
    q.projected = projected.data();
  }
  ScanExact(q, begin, filter, want, out);
}

void Memory::NearestExact(const search::Vector& g, int k, std::vector<Match>* out) const {
  out->clear();
  if (size_ == 0 || k < 1) return;
  const size_t want = std::min(static_cast<size_t>(k), size_);
  out->reserve(want);
  Query q;
  q.g = g.data();
  q.gg = g.squaredNorm();
  ScanExact(q, 0, false, want, out);
}

Memory::Overlap Memory::BestOverlap(const float* sqrt_v, const bool* competent) const {
  Overlap best{0, -std::numeric_limits<float>::infinity()};
  auto offer = [&](size_t i, float bc) {
    if (bc > best.coefficient || (bc == best.coefficient && i < best.index)) best = {i, bc};
  };
  auto wanted = [&](const Experience& e) { return !competent || e.competent == *competent; };
  size_t begin = 0;
  if (graphs_ && graphs_->overlap) {
    search::Neighbours nb = graphs_->overlap->SearchOne(sqrt_v, 4);
    thread_local std::vector<float> gathered;
    gathered.resize(static_cast<size_t>(environments_));
    for (int i : nb.indices) {
      const size_t index = static_cast<size_t>(i);
      if (!wanted(entry(index))) continue;
      SqrtRelatedness(index, gathered.data());
      offer(index, search::DotProduct(gathered.data(), sqrt_v, environments_));
    }
    begin = graphs_->rows;
  }
  // Every row's coefficient at once: the environment-major rows weighted by
  // the frame's square roots (no horizontal sums over 15-odd numbers).
  thread_local std::vector<float> scratch;
  for (size_t c = 0; c < chunks_.size(); ++c) {
    const size_t first = std::max(begin, starts_[c]);
    const Chunk& chunk = *chunks_[c];
    const size_t end = std::min(size_, starts_[c] + chunk.capacity);
    if (first >= end) continue;
    scratch.resize(end - first);
    search::WeightedSumOfRows(chunk.sqrt_relatedness.data() + (first - starts_[c]), environments_,
                              static_cast<int64_t>(end - first),
                              static_cast<int64_t>(chunk.capacity), sqrt_v, scratch.data());
    for (size_t i = first; i < end; ++i) {
      if (wanted(chunk.entries[i - starts_[c]])) offer(i, scratch[i - first]);
    }
  }
  return best;
}

}  // namespace kenning::reasoning
