#include "base/progress.h"

#include <unistd.h>

#include <algorithm>
#include <utility>

namespace kenning {

Progress::Progress(std::string label, uint64_t total, std::FILE* out)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      tty_(isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Update(uint64_t done) {
  if (finished_ || done < done_) return;
  done_ = done;
  auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    Draw(false);
    return;
  }
  if (total_ == 0) return;
  int decile = static_cast<int>(std::min<uint64_t>(done_ * 10 / total_, 10));
  if (decile > last_decile_ && decile < 10) {
    last_decile_ = decile;
    Draw(false);
  }
}

void Progress::Finish() {
  if (finished_) return;
  if (total_ > 0) done_ = std::max(done_, total_);
  Draw(true);
  finished_ = true;
}

void Progress::Draw(bool final_line) {
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (total_ == 0) {
    std::fprintf(out_, "%s%s: %llu (%.1f s)%s", tty_ ? "\r" : "", label_.c_str(),
                 static_cast<unsigned long long>(done_), seconds,
                 (final_line || !tty_) ? "\n" : "");
    std::fflush(out_);
    return;
  }
  double fraction = std::min(1.0, static_cast<double>(done_) / static_cast<double>(total_));
  if (tty_) {
    constexpr int kWidth = 30;
    int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '#');
    bar.append(kWidth - filled, '.');
    std::fprintf(out_, "\r%s [%s] %3d%% (%llu/%llu, %.1f s)%s", label_.c_str(), bar.c_str(),
                 static_cast<int>(fraction * 100), static_cast<unsigned long long>(done_),
                 static_cast<unsigned long long>(total_), seconds, final_line ? "\n" : "");
  } else {
    std::fprintf(out_, "%s: %d%% (%llu/%llu, %.1f s)\n", label_.c_str(),
                 static_cast<int>(fraction * 100), static_cast<unsigned long long>(done_),
                 static_cast<unsigned long long>(total_), seconds);
  }
  std::fflush(out_);
}

}  // namespace kenning
