#include "embeddings/batched_scan.h"

#include "embeddings/dot_product.h"

namespace kenning {

void BatchedScan::DotProducts(const float* a, int64_t rows, int cols, const float* x, float* out) {
  Scan mine{a, rows, cols, x, out};
  std::unique_lock lock(mu_);
  pending_.push_back(&mine);
  while (!mine.done) {
    if (running_) {
      finished_.wait(lock);
      continue;
    }
    // This thread runs the next pass: the oldest pending scan and up to
    // kMaxBatch − 1 others of the same matrix, in arrival order.
    running_ = true;
    const Scan& first = *pending_.front();
    const float* xs[kMaxBatch];
    float* outs[kMaxBatch];
    Scan* batch[kMaxBatch];
    int count = 0;
    for (auto it = pending_.begin(); it != pending_.end() && count < kMaxBatch;) {
      Scan* s = *it;
      if (s->a == first.a && s->rows == first.rows && s->cols == first.cols) {
        batch[count] = s;
        xs[count] = s->x;
        outs[count] = s->out;
        ++count;
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
    const float* matrix = batch[0]->a;
    const int64_t n = batch[0]->rows;
    const int d = batch[0]->cols;
    lock.unlock();
    DotProductsMany(matrix, n, d, xs, count, outs);
    lock.lock();
    for (int i = 0; i < count; ++i) batch[i]->done = true;
    ++counts_.passes;
    counts_.scans += count;
    running_ = false;
    finished_.notify_all();
  }
}

BatchedScan::Counts BatchedScan::counts() const {
  std::lock_guard lock(mu_);
  return counts_;
}

}  // namespace kenning
