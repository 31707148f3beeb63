#pragma once
// Progress bars on stderr for work that takes more than a moment: drawn only when enabled (stderr
// is a terminal and not --quiet), at most ~10 times a second, and never for work shorter than
// half a second. FractionBar draws a fraction done; ProgressBar is one for a simulation (an
// observer).
#include <chrono>
#include <cmath>
#include <cstdio>

#include "fleetform/sim/simulation.hpp"

namespace fleetform::cli {

class FractionBar {
 public:
  explicit FractionBar(bool enabled) : enabled_(enabled) { restart(); }

  void restart() { start_ = last_ = std::chrono::steady_clock::now(); }
  /// Draws `fraction` (0..1) done, with the time left estimated from the time so far.
  void update(double fraction) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    if (!shown_ && now - start_ < std::chrono::milliseconds(500)) return;  // a moment: no bar
    last_ = now;
    shown_ = true;
    const int width = 40;
    const int filled = static_cast<int>(fraction * width);
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  %.0f s left ", filled,
                 "########################################", width - filled, "", 100.0 * fraction,
                 eta);
    std::fflush(stderr);
  }
  /// Erases the bar (e.g. before an error message when the work failed mid-way).
  void clear() {
    if (shown_) {
      std::fprintf(stderr, "\r%*s\r", 70, "");
      std::fflush(stderr);
      shown_ = false;
    }
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

class ProgressBar final : public sim::Observer {
 public:
  explicit ProgressBar(bool enabled) : bar_(enabled) {}

  void on_start(const sim::Simulation& sim) override {
    const auto& sc = sim.scenario();
    total_ = std::llround(sc.duration / sc.dt.control);
    bar_.restart();
  }
  void on_tick(const sim::Simulation& sim) override {
    bar_.update(total_ > 0 ? static_cast<double>(sim.tick()) / total_ : 1.0);
  }
  void on_finish(const sim::Simulation&, sim::Status) override { clear(); }
  /// Erases the bar (e.g. before an error message when the run failed mid-way).
  void clear() { bar_.clear(); }

 private:
  FractionBar bar_;
  long long total_ = 0;
};

}  // namespace fleetform::cli
