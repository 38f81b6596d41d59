#ifndef KENNING_EMBEDDINGS_BATCHED_SCAN_H_
#define KENNING_EMBEDDINGS_BATCHED_SCAN_H_

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>

namespace kenning {

//! Coalesces concurrent scans of the same matrix into shared passes.
//!
//! Every request thread of the server scans the whole reference set once per
//! frame. Alone, such a scan is bound by memory bandwidth; scans that arrive
//! while another is running wait for it and then run together as one
//! DotProductsMany pass, which reads each row once for all of them. A scan
//! that finds nothing running starts at once, so an idle service adds no
//! latency. Results are bit-identical to DotProducts.
//!
//! Thread-safe; one instance may serve several matrices (a pass only groups
//! scans of the same matrix and shape).
class BatchedScan {
 public:
  //! At most this many queries share one pass (beyond it the pass's own
  //! latency grows while bandwidth is no longer the limit).
  static constexpr int kMaxBatch = 8;

  //! out[i] = row i of `a` (rows × cols, row-major) · x, like DotProducts.
  void DotProducts(const float* a, int64_t rows, int cols, const float* x, float* out);

  //! Passes run so far and the scans they served (for metrics and tests).
  struct Counts {
    int64_t passes = 0, scans = 0;
  };
  Counts counts() const;

 private:
  struct Scan {
    const float* a;
    int64_t rows;
    int cols;
    const float* x;
    float* out;
    bool done = false;
  };

  mutable std::mutex mu_;
  std::condition_variable finished_;
  std::deque<Scan*> pending_;
  bool running_ = false;
  Counts counts_;
};

}  // namespace kenning

#endif  // KENNING_EMBEDDINGS_BATCHED_SCAN_H_
