// The run loop every model shares (app/run_loop.hpp): slices to the output times, the checks
// after every slice, the time-series and field-output cadences, the progress line, the stop path
// and the end of the run.
#include "app/run_loop.hpp"

#include "app/exit_codes.hpp"
#include "app/interrupt.hpp"
#include "app/process_memory.hpp"
#include "io/checkpoint.hpp"
#include "io/progress.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sl {

int run_loop(RunModel& m, const RunLoopSettings& s, io::RunOutput& out) {
  constexpr double eps = 1e-12;  // times closer than this are the same time
  const auto wall0 = std::chrono::steady_clock::now();
  const double cells = static_cast<double>(out.grid().cells());
  const std::string summary_path = out.csv_path().substr(0, out.csv_path().size() - 4) + ".summary.csv";
  // <stem>.summary.csv at any end: how the run ended and what it cost, then the model's figures.
  auto write_summary = [&](const std::string& state, const std::string& reason) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cell_steps = cells * static_cast<double>(m.steps());
#ifdef _OPENMP
    const int threads = omp_get_max_threads();
#else
    const int threads = 1;
#endif
    std::vector<SummaryRow> rows{
        {"status", state, "", "how the run ended (HDF5 /status state)"},
        {"reason", reason, "", "why it ended"},
        {"t_reached", summary_number(m.time()), "s", "simulated time reached"},
        {"t_end", summary_number(s.t_end), "s", "run.t_end"},
        {"steps", std::to_string(m.steps()), "1", "time steps"},
        {"cells", summary_number(cells), "1", "grid cells"},
        {"threads", std::to_string(threads), "1", "OpenMP threads"},
        {"wall_s", summary_number(wall), "s", "wall time of the time loop (setup excluded)"},
        {"cell_steps_per_s", wall > 0.0 && m.steps() > 0 ? summary_number(cell_steps / wall) : "", "1/s",
         "cells x steps / wall_s"}};
    const ProcessMemory mem = process_memory();
    if (mem.peak_bytes > 0) {
      rows.push_back({"peak_memory", summary_number(static_cast<double>(mem.peak_bytes)), "B",
                      "peak resident memory of the process so far (VmHWM), code and libraries included"});
      rows.push_back({"peak_memory_per_cell", summary_number(static_cast<double>(mem.peak_bytes) / cells), "B",
                      "peak_memory / cells"});
      rows.push_back({"code_memory", summary_number(static_cast<double>(mem.file_bytes)), "B",
                      "of peak_memory: the executable and libraries mapped from files (RssFile at the end)"});
    }
    m.summary(rows);
    write_summary_csv(summary_path, rows);
    return wall;
  };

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
  // With checkpoints: how many rows are written. A checkpoint holds their count and the rows not
  // yet in the output file (RunOutput::pending_samples, at most 2 s of wall time's); a restart
  // takes the ones before from the file (RunOutput::adopt_samples). No flush is added for it:
  // a kill inside a flush is what can leave a file with an unreadable object.
  const bool checkpoints = s.checkpoint_interval > 0.0;
  std::size_t written_rows = 0;
  auto append = [&](const std::vector<double>& r) {
    out.append_sample(r);
    ++written_rows;
  };
  auto take_samples = [&] {
    rows.clear();
    m.take_samples(rows);
    for (auto& r : rows) {
      if (r.front() >= next_ts - eps) {
        append(r);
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
    if (holding) append(held);
    holding = false;
  };

  // Checkpoints at multiples of the interval: the loop's cadences and rows, and the model.
  double next_checkpoint = s.checkpoint_interval;
  // The end of the slice being run: a signal may stop the model inside it, and a restart must end
  // that slice where the uninterrupted run did (a model's steps may depend on where slices end).
  double slice_target = -1.0, pending_target = -1.0;
  auto write_checkpoint = [&] {
    Archive a = s.checkpoint_base;
    const auto& tail = out.pending_samples();
    std::vector<double> flat;
    for (const auto& r : tail) flat.insert(flat.end(), r.begin(), r.end());
    a.ints["loop.shape"] = {static_cast<std::int64_t>(written_rows), static_cast<std::int64_t>(written_rows - tail.size()),
                            static_cast<std::int64_t>(tail.empty() ? 0 : tail.front().size())};
    a.num["loop.tail"] = std::move(flat);
    a.num["loop.scalars"] = {next_ts, t_accumulated, t_snapshot, next_checkpoint, m.time()};
    a.ints["loop.counters"] = {n_out, holding ? 1 : 0, static_cast<std::int64_t>(out.snapshots()), m.steps()};
    a.num["loop.held"] = held;
    a.num["loop.target"] = {m.time() < slice_target - eps ? slice_target : -1.0};
    m.save_state(a);
    io::write_checkpoint(s.checkpoint_path, a);
  };
  if (s.resume) {
    const Archive& a = *s.resume;
    const std::vector<double>& sc = a.get_num("loop.scalars");
    const std::vector<std::int64_t>& co = a.get_ints("loop.counters");
    const std::vector<std::int64_t>& sh = a.get_ints("loop.shape");
    if (sc.size() != 5 || co.size() != 4 || sh.size() != 3) throw std::runtime_error("checkpoint: loop state of the wrong size");
    next_ts = sc[0], t_accumulated = sc[1], t_snapshot = sc[2], next_checkpoint = sc[3];
    n_out = static_cast<long>(co[0]);
    held = a.get_num("loop.held");
    pending_target = a.scalar("loop.target");
    m.load_state(a);
    // the rows up to the checkpoint: those in the previous output's file adopted (run_case), then
    // the checkpoint's own
    const std::vector<double>& tail = a.get_num("loop.tail");
    const std::size_t nc = static_cast<std::size_t>(sh[2]), nt = static_cast<std::size_t>(sh[0] - sh[1]);
    if (tail.size() != nt * nc) throw std::runtime_error("checkpoint: time-series rows of the wrong size");
    for (std::size_t i = 0; i < nt; ++i)
      out.append_sample(std::vector<double>(tail.begin() + static_cast<std::ptrdiff_t>(i * nc),
                                            tail.begin() + static_cast<std::ptrdiff_t>((i + 1) * nc)));
    written_rows = static_cast<std::size_t>(sh[0]);
    if (out.samples() != written_rows)
      throw std::runtime_error("checkpoint: counts " + std::to_string(written_rows) + " time-series rows, the output holds " +
                               std::to_string(out.samples()));
    holding = co[1] != 0;
  }

  io::Progress progress(s.t_end, s.progress);
  // A stop before t_end that is not the model's own (a numerical failure, a signal): the output
  // so far is kept, marked with the state and the reason.
  auto stop = [&](const std::string& state, const std::string& cause, int code) {
    progress.finish();
    if (checkpoints && state == "interrupted") {
      // The state where the signal stopped it, before the held sample is written out: a restart
      // continues as if there had been no signal.
      take_samples();
      write_checkpoint();
      std::cerr << "sidelaunch: checkpoint at t = " << m.time() << " s in " << s.checkpoint_path
                << "; `sidelaunch restart` continues the run\n";
    }
    flush_samples();
    m.write_records(out);
    out.set_status(state, m.time(), "step " + std::to_string(m.steps()) + ": " + cause);
    out.close();
    write_summary(state, "step " + std::to_string(m.steps()) + ": " + cause);
    std::cerr << "sidelaunch: run " << state << " at step " << m.steps() << ", t = " << m.time() << " s: " << cause
              << "; the output up to there is kept in " << out.h5_path() << "\n";
    return code;
  };
  const auto interrupt_requested = [] { return interrupted() != 0; };

  if (!s.resume) write_snapshot();
  while (!m.finished() && m.time() < s.t_end - eps) {
    const double t_out = std::min(s.t_end, next_output());
    double t_target = std::min(t_out, m.time() + m.max_slice());
    if (pending_target > 0.0) {  // a restart inside a slice: the rest of it first
      t_target = pending_target;
      pending_target = -1.0;
    }
    slice_target = t_target;
    const std::string failure = m.advance(t_target, interrupt_requested);
    if (const std::string what = m.non_finite(); !what.empty()) return stop("failed", what, kExitNumerical);
    if (!failure.empty()) return stop("failed", failure, kExitNumerical);
    take_samples();
    if (m.time() >= t_out - eps) {
      write_snapshot();
      ++n_out;
      t_accumulated += s.output_interval;
    }
    if (checkpoints && m.time() >= next_checkpoint - eps && m.time() < s.t_end - eps && !m.finished()) {
      while (next_checkpoint <= m.time() + eps) next_checkpoint += s.checkpoint_interval;
      write_checkpoint();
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
  const double wall = write_summary(end.state, end.reason);
  m.print_summary(std::cout);
  std::cout << "sidelaunch: " << m.steps() << " steps in " << wall << " s wall";
  if (wall > 0.0 && m.steps() > 0)
    std::cout << " (" << cells * static_cast<double>(m.steps()) / wall << " cell-steps/s on " << cells << " cells)";
  if (const ProcessMemory mem = process_memory(); mem.peak_bytes > 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "\nsidelaunch: peak memory %.1f MiB, %.0f B per cell (%.1f MiB of it code and libraries)",
                  static_cast<double>(mem.peak_bytes) / 1048576.0, static_cast<double>(mem.peak_bytes) / cells,
                  static_cast<double>(mem.file_bytes) / 1048576.0);
    std::cout << buf;
  }
  std::cout << "\nsidelaunch: wrote " << out.h5_path() << ", " << out.xmf_path() << ", " << out.csv_path() << ", "
            << summary_path << "\n";
  return end.exit_code;
}

}  // namespace sl
