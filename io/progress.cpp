// Progress line on stderr: "t = 1.234 / 3 s  step 1234  dt = 1.2e-03 s  ETA 0:01:23",
// redrawn in place with '\r' when stderr is a terminal, never written otherwise.
#include "io/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace sl::io {

Progress::Progress(double t_end, int enabled)
    : t_end_(t_end), enabled_(enabled < 0 ? isatty(STDERR_FILENO) != 0 : enabled != 0),
      start_(std::chrono::steady_clock::now()), last_(start_ - std::chrono::seconds(1)) {}

std::string Progress::line(double t, double t_end, long step, double dt, double elapsed_s) {
  char eta[32] = "--:--:--";
  if (t > 0.0 && t < t_end) {
    const double rem = elapsed_s * (t_end - t) / t;
    const long s = std::lround(rem);
    std::snprintf(eta, sizeof eta, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else if (t >= t_end) {
    std::snprintf(eta, sizeof eta, "0:00:00");
  }
  char b[160];
  std::snprintf(b, sizeof b, "t = %.4f / %g s  step %ld  dt = %.3e s  ETA %s", t, t_end, step, dt, eta);
  return b;
}

void Progress::update(double t, long step, double dt) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double el = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r%s\033[K", line(t, t_end_, step, dt, el).c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (enabled_ && drawn_) {
    std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
  drawn_ = false;
}

}  // namespace sl::io
