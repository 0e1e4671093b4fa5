// Progress on stderr for long steps, shown only when stderr is a terminal.
#pragma once

#include <atomic>
#include <chrono>
#include <string>

namespace ird {

/// Thread-safe progress line "label: done/total (pct%)", redrawn at most every 100 ms.
class Progress {
 public:
  /// `enabled` false (or stderr not a terminal) makes every call a no-op.
  Progress(std::string label, long total, bool enabled = true);
  ~Progress();
  /// Records that `n` more items are done.
  void advance(long n = 1);
  /// Sets the count done and a note shown after it ("3/5 (60%) attempt 2, 41 drawn"), for
  /// work whose total is not the whole story (rejection sampling). One thread only.
  void set(long done, std::string note);
  /// Clears the line.
  void finish();

 private:
  std::string label_, note_;
  long total_;
  bool active_;
  std::atomic<long> done_{0};
  std::atomic<long long> last_draw_ns_{0};
  void draw(long done);
};

}  // namespace ird
