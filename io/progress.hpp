// Progress of a run on stderr (simulated time, step, time step, ETA). On a terminal one line is
// redrawn in place at most 10 times a second; otherwise (a batch job writing stderr to a file or a
// pipe) a full line is printed every `line_interval_s` of wall time, so a log shows the run is
// alive without filling up.
#pragma once
#include <chrono>
#include <string>

namespace sl::io {

class Progress {
 public:
  enum class Mode { off, tty, lines };
  // enabled: -1 = a terminal redraws, anything else prints lines; 0 = off; 1 = on (as -1).
  explicit Progress(double t_end, int enabled = -1, double line_interval_s = 5.0);
  void update(double t, long step, double dt);
  // Ends the redrawn line (if any was drawn).
  void finish();
  bool enabled() const { return mode_ != Mode::off; }
  Mode mode() const { return mode_; }
  // The text of one progress line (without the carriage return); eta_s < 0: not yet known.
  static std::string line(double t, double t_end, long step, double dt, double eta_s);
  // Remaining wall time from the pace since the first update (setup and start-up excluded):
  // unknown (< 0) until 1 s of wall time and 1 % of the simulated time have passed since then.
  static double eta(double t0, double wall0, double t, double wall, double t_end);

 private:
  double t_end_;
  Mode mode_;
  double line_interval_;
  bool drawn_ = false, started_ = false;
  double t_first_ = 0.0;
  std::chrono::steady_clock::time_point start_, first_, last_;
};

}  // namespace sl::io
