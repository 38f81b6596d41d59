#ifndef KENNING_SEARCH_BATCHED_SCAN_H_
#define KENNING_SEARCH_BATCHED_SCAN_H_

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>

#include "search/half.h"

namespace kenning::search {

//! Coalesces concurrent scans of the same matrix into shared passes that
//! the threads of the pass's scans work on together.
//!
//! Every request thread of the server scans the whole reference set once per
//! frame. Alone, such a scan is bound by memory bandwidth. Scans that arrive
//! while a pass is running queue, and the moment it ends they start together
//! as the next pass: one DotProductsMany pass that reads each row once for
//! all of them (bench/scan_bench: a pass of 8 costs about as much as 2 lone
//! scans). A pass is cut into blocks of rows that every thread whose scan is
//! in it takes, so a pass of several scans uses every core. Threads queued
//! for the next pass only wait: a thread that helped the running pass would
//! end it sooner and keep the next one small, which measured slower in the
//! service (more lone, bandwidth-bound scans). A scan that finds nothing
//! running starts at once, so an idle service adds no latency. Results are
//! bit-identical to DotProducts.
//!
//! Thread-safe; one instance may serve several matrices (a pass only groups
//! scans of the same matrix and shape).
class BatchedScan {
  struct Pass;

 public:
  //! At most this many queries share one pass (beyond it the pass's own
  //! latency grows while the tiles are no faster).
  static constexpr int kMaxBatch = 8;
  //! Rows per block of a pass.
  static constexpr int64_t kBlockRows = 128;

  //! out[i] = row i of `a` (rows × cols, row-major) · x, like DotProducts.
  void DotProducts(const float* a, int64_t rows, int cols, const float* x, float* out);
  //! The same for half rows (bit-identical to the Half DotProducts).
  void DotProducts(const Half* a, int64_t rows, int cols, const float* x, float* out);

  //! Passes run so far and the scans they served (for metrics and tests).
  struct Counts {
    int64_t passes = 0, scans = 0;
  };
  Counts counts() const;

 private:
  // The rows of a scan: floats or halves.
  struct Rows {
    const void* data;
    bool half;
    bool operator==(const Rows& o) const { return data == o.data && half == o.half; }
  };
  struct Scan {
    Rows a;
    int64_t rows;
    int cols;
    const float* x;
    float* out;
    const Pass* pass = nullptr;  // the pass it is in, once started
    bool done = false;
  };

  void Run(Rows a, int64_t rows, int cols, const float* x, float* out);
  // Makes a pass of pending scans the running one (mu_ held, pending_ not
  // empty).
  void StartPass();
  // Computes blocks of `pass` until none is left; true if this thread
  // finished the pass's last block.
  static bool Work(Pass& pass);

  mutable std::mutex mu_;
  std::condition_variable finished_;
  std::deque<Scan*> pending_;
  std::shared_ptr<Pass> running_;
  Counts counts_;
};

}  // namespace kenning::search

#endif  // KENNING_SEARCH_BATCHED_SCAN_H_
