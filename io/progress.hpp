// Progress line on stderr (simulated time, step, time step, ETA) for interactive runs only:
// shown when stderr is a terminal (isatty), silent otherwise (batch jobs, CI, pipes).
#pragma once
#include <chrono>
#include <string>

namespace sl::io {

class Progress {
 public:
  // enabled: -1 = decide by isatty(stderr), 0 = off, 1 = on.
  explicit Progress(double t_end, int enabled = -1);
  // Redraws at most 10 times a second.
  void update(double t, long step, double dt);
  // Ends the line (if any was drawn).
  void finish();
  bool enabled() const { return enabled_; }
  // The text of one progress line (without the carriage return); ETA from the wall time per
  // simulated second so far.
  static std::string line(double t, double t_end, long step, double dt, double elapsed_s);

 private:
  double t_end_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace sl::io
