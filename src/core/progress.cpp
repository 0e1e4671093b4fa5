#include "ird/core/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace ird {

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)), total_(total), active_(enabled && isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() { finish(); }

void Progress::advance(long n) {
  if (!active_) return;
  long done = done_ += n;
  auto now = std::chrono::steady_clock::now().time_since_epoch();
  long long ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
  long long last = last_draw_ns_.load();
  // Redraw at most every 100 ms; one thread wins the race to draw.
  if (ns - last > 100'000'000 && last_draw_ns_.compare_exchange_strong(last, ns)) draw(done);
}

void Progress::set(long done, std::string note) {
  if (!active_) return;
  done_ = done;
  note_ = std::move(note);
  advance(0);
}

void Progress::draw(long done) {
  double pct = total_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 0;
  // \033[K: a shorter line must not leave the end of a longer one.
  std::fprintf(stderr, "\r%s: %ld/%ld (%.0f%%)%s%s\033[K", label_.c_str(), done, total_, pct, note_.empty() ? "" : " ",
               note_.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (!active_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  active_ = false;
}

}  // namespace ird
