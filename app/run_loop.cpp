// The run loop every model shares (app/run_loop.hpp): slices to the output times, the checks
// after every slice, the time-series and field-output cadences, the progress line, the stop path
// and the end of the run.
#include "app/run_loop.hpp"

#include "app/exit_codes.hpp"
#include "app/interrupt.hpp"
#include "io/progress.hpp"

#include <algorithm>
#include <iostream>

namespace sl {

int run_loop(RunModel& m, const RunLoopSettings& s, io::RunOutput& out) {
  constexpr double eps = 1e-12;  // times closer than this are the same time

  // The field outputs: at the start, at every output time (the last one clamped to t_end) and
  // where the run ended if that is none of them.
  long n_out = 1;
  double t_accumulated = s.output_interval;
  auto next_output = [&] {
    return m.output_clock() == OutputClock::multiples ? static_cast<double>(n_out) * s.output_interval : t_accumulated;
  };
  double t_snapshot = m.time();
  auto write_snapshot = [&] {
    t_snapshot = m.time();
    io::Snapshot snap;
    if (m.snapshot(snap)) out.write_snapshot(snap);
  };

  // The time series: a row when output.timeseries_interval has passed since the last one
  // written, and the last row of the run (held back until it is known to be the last).
  double next_ts = 0.0;
  std::vector<std::vector<double>> rows;
  std::vector<double> held;
  bool holding = false;
  auto take_samples = [&] {
    rows.clear();
    m.take_samples(rows);
    for (auto& r : rows) {
      if (r.front() >= next_ts - eps) {
        out.append_sample(r);
        next_ts = r.front() + s.timeseries_interval;
        holding = false;
      } else {
        held = std::move(r);
        holding = true;
      }
    }
  };
  auto flush_samples = [&] {
    take_samples();
    if (holding) out.append_sample(held);
    holding = false;
  };

  io::Progress progress(s.t_end, s.progress);
  // A stop before t_end that is not the model's own (a numerical failure, a signal): the output
  // so far is kept, marked with the state and the reason.
  auto stop = [&](const std::string& state, const std::string& cause, int code) {
    progress.finish();
    flush_samples();
    m.write_records(out);
    out.set_status(state, m.time(), "step " + std::to_string(m.steps()) + ": " + cause);
    out.close();
    std::cerr << "sidelaunch: run " << state << " at step " << m.steps() << ", t = " << m.time() << " s: " << cause
              << "; the output up to there is kept in " << out.h5_path() << "\n";
    return code;
  };
  const auto interrupt_requested = [] { return interrupted() != 0; };

  write_snapshot();
  while (!m.finished() && m.time() < s.t_end - eps) {
    const double t_out = std::min(s.t_end, next_output());
    const double t_target = std::min(t_out, m.time() + m.max_slice());
    const std::string failure = m.advance(t_target, interrupt_requested);
    if (const std::string what = m.non_finite(); !what.empty()) return stop("failed", what, kExitNumerical);
    if (!failure.empty()) return stop("failed", failure, kExitNumerical);
    take_samples();
    if (m.time() >= t_out - eps) {
      write_snapshot();
      ++n_out;
      t_accumulated += s.output_interval;
    }
    progress.update(m.time(), m.steps(), m.last_dt());
    if (const int sig = interrupted()) return stop("interrupted", "signal " + std::to_string(sig), kExitInterrupted + sig);
  }
  progress.finish();
  flush_samples();
  if (m.time() > t_snapshot + eps) write_snapshot();
  m.write_records(out);
  const RunEnding end = m.conclude(out);
  out.set_status(end.state, m.time(), end.reason);
  out.close();
  m.print_summary(std::cout);
  std::cout << "sidelaunch: wrote " << out.h5_path() << ", " << out.xmf_path() << ", " << out.csv_path() << "\n";
  return end.exit_code;
}

}  // namespace sl
