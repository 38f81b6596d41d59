#ifndef KENNING_BASE_PROGRESS_H_
#define KENNING_BASE_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace kenning {

//! Reports the progress of long work on a stream (stderr by default): a
//! redrawn bar when the stream is a terminal, plain "label: 40% (n/total)"
//! lines every 10% otherwise, so logs stay readable. Not thread-safe: one
//! owner calls Update.
class Progress {
 public:
  //! `total` may be 0 when unknown (then counts are shown without a percentage).
  Progress(std::string label, uint64_t total, std::FILE* out = stderr);
  ~Progress();

  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  //! Sets the amount done so far (monotone; smaller values are ignored).
  void Update(uint64_t done);
  //! Marks the work complete and prints the final line once.
  void Finish();

  //! Forces the plain-line mode (tests, or --no-progress).
  void set_plain(bool plain) { tty_ = !plain; }

 private:
  void Draw(bool final_line);

  std::string label_;
  uint64_t total_;
  uint64_t done_ = 0;
  std::FILE* out_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace kenning

#endif  // KENNING_BASE_PROGRESS_H_
