#pragma once
// A progress bar on stderr for runs that take more than a moment (issue 5): drawn only when
// enabled (stderr is a terminal and not --quiet), at most ~10 times a second, never for short runs.
#include <chrono>
#include <cstdio>

namespace fleetform::sim {

class Progress {
 public:
  Progress(long long total, bool enabled)
      : total_(total), enabled_(enabled), start_(std::chrono::steady_clock::now()), last_(start_) {}
  void update(long long done) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    if (!shown_ && now - start_ < std::chrono::milliseconds(500)) return;  // a moment: no bar
    last_ = now;
    shown_ = true;
    const double fraction = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
    const int width = 40;
    const int filled = static_cast<int>(fraction * width);
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  %.0f s left ", filled,
                 "########################################", width - filled, "", 100.0 * fraction,
                 eta);
    std::fflush(stderr);
  }
  void done() {
    if (shown_) {
      std::fprintf(stderr, "\r%*s\r", 70, "");
      std::fflush(stderr);
    }
  }

 private:
  long long total_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace fleetform::sim
