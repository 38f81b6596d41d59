#include "search/batched_scan.h"

#include <algorithm>

#include "search/dot_product.h"

namespace kenning::search {

struct BatchedScan::Pass {
  Rows a{nullptr, false};
  int64_t rows = 0;
  int cols = 0;
  int count = 0;
  const float* xs[kMaxBatch];
  float* outs[kMaxBatch];
  Scan* scans[kMaxBatch];
  int64_t blocks = 0;
  std::atomic<int64_t> next{0};      // the next block to take
  std::atomic<int64_t> finished{0};  // blocks computed
};

void BatchedScan::StartPass() {
  // The oldest pending scan and up to kMaxBatch − 1 others of the same
  // matrix, in arrival order.
  auto pass = std::make_shared<Pass>();
  const Scan& first = *pending_.front();
  pass->a = first.a;
  pass->rows = first.rows;
  pass->cols = first.cols;
  for (auto it = pending_.begin(); it != pending_.end() && pass->count < kMaxBatch;) {
    Scan* s = *it;
    if (s->a == pass->a && s->rows == pass->rows && s->cols == pass->cols) {
      s->pass = pass.get();
      pass->scans[pass->count] = s;
      pass->xs[pass->count] = s->x;
      pass->outs[pass->count] = s->out;
      ++pass->count;
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  pass->blocks = (pass->rows + kBlockRows - 1) / kBlockRows;
  running_ = std::move(pass);
}

bool BatchedScan::Work(Pass& pass) {
  bool last = false;
  for (int64_t b = pass.next.fetch_add(1); b < pass.blocks; b = pass.next.fetch_add(1)) {
    const int64_t first = b * kBlockRows;
    const int64_t n = std::min(kBlockRows, pass.rows - first);
    float* outs[kMaxBatch];
    for (int q = 0; q < pass.count; ++q) outs[q] = pass.outs[q] + first;
    auto block = [&](const auto* rows) {
      DotProductsMany(rows + first * pass.cols, n, pass.cols, pass.xs, pass.count, outs);
    };
    if (pass.a.half) {
      block(static_cast<const Half*>(pass.a.data));
    } else {
      block(static_cast<const float*>(pass.a.data));
    }
    last = pass.finished.fetch_add(1) + 1 == pass.blocks;
  }
  return last;
}

void BatchedScan::DotProducts(const float* a, int64_t rows, int cols, const float* x, float* out) {
  Run({a, false}, rows, cols, x, out);
}

void BatchedScan::DotProducts(const Half* a, int64_t rows, int cols, const float* x, float* out) {
  Run({a, true}, rows, cols, x, out);
}

void BatchedScan::Run(Rows a, int64_t rows, int cols, const float* x, float* out) {
  if (rows <= 0) return;
  Scan mine{a, rows, cols, x, out};
  std::unique_lock lock(mu_);
  pending_.push_back(&mine);
  if (!running_) StartPass();
  while (!mine.done) {
    std::shared_ptr<Pass> pass = running_;
    if (mine.pass != pass.get() || pass->next.load() >= pass->blocks) {
      finished_.wait(lock);  // not in the running pass, or nothing left to take
      continue;
    }
    lock.unlock();
    const bool last = Work(*pass);
    lock.lock();
    if (!last) continue;
    for (int i = 0; i < pass->count; ++i) pass->scans[i]->done = true;
    ++counts_.passes;
    counts_.scans += pass->count;
    // The scans that queued during this pass start together now, before
    // this thread returns and could start a pass of its next scan alone.
    running_ = nullptr;
    if (!pending_.empty()) StartPass();
    finished_.notify_all();
  }
}

BatchedScan::Counts BatchedScan::counts() const {
  std::lock_guard lock(mu_);
  return counts_;
}

}  // namespace kenning::search
