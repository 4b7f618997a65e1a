// The launch of chapter 2 (phases 1-3, transitions, events; motion/launch.hpp) with the water's
// wrench from the exactly clipped submerged hull below the still-water level (Archimedes) plus a
// linear damping of the wetted hull: the quick first estimate of a launch, without the flow
// solver. Writes the body time series (HDF5 /timeseries and CSV), the events (HDF5 /events and
// CSV), the solid's F_b and labels (canal and hull at its pose; those of output.fields) at every
// output time, and the verdict: ok only when t_end is reached with no risk event.
#include "app/case_setup.hpp"
#include "app/exit_codes.hpp"
#include "app/interrupt.hpp"
#include "app/output_docs.hpp"
#include "app/run_models.hpp"
#include "io/progress.hpp"
#include "motion/launch_report.hpp"
#include "solver/apertures_builder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

namespace sl {

namespace {
std::vector<double> sample_row(const motion::LaunchSample& s) {
  std::vector<double> r = {s.t, static_cast<double>(static_cast<int>(s.phase)), s.state.x.x(), s.state.x.y(),
                           s.state.x.z(), s.state.q.w(), s.state.q.x(), s.state.q.y(), s.state.q.z(),
                           s.state.v.x(), s.state.v.y(), s.state.v.z(), s.state.omega.x(), s.state.omega.y(),
                           s.state.omega.z(), s.y_G, s.z_G, s.phi_G, s.N, s.W};
  for (int i = 0; i < 3; ++i) r.push_back(s.hydro.force[i]);
  for (int i = 0; i < 3; ++i) r.push_back(s.hydro.torque[i]);
  for (int i = 0; i < 3; ++i) r.push_back(s.wind.force[i]);
  for (int i = 0; i < 3; ++i) r.push_back(s.wind.torque[i]);
  r.push_back(s.dt);
  r.push_back(s.iterations);
  r.push_back(s.left_chine.y());
  r.push_back(s.left_chine.z());
  r.push_back(s.right_chine.y());
  r.push_back(s.right_chine.z());
  return r;
}
}  // namespace

int run_hydrostatic_launch(const config::Case& c, const RunOptions& opt, io::RunOutput& out) {
  const Grid g = make_grid(c);
  const Comm comm(g);
  const geo::Canal canal = make_canal(c, g);
  const std::unique_ptr<geo::Hull> hull = make_hull(c);
  const motion::HydrostaticWrench hydro(*hull, make_hydrostatic_params(c, canal));
  const motion::LaunchParams params = make_launch_params(c);
  motion::Launch launch(params, *hull, hydro, &canal);

  out.set_timeseries_columns(launch_columns());
  out.write_attribute("/timeseries", "phase_codes", kPhaseCodes);
  out.write_attribute("/timeseries", "heel_convention", kHeelConvention);
  const double t_end = c.f("run.t_end"), interval = c.f("output.interval");
  const double ts_interval = c.f("output.timeseries_interval");
  // The solid's geometry at the output times: the fields of output.fields this model has.
  const auto& names = c.strings("output.fields");
  const bool want_Fb = std::find(names.begin(), names.end(), "F_b") != names.end();
  const bool want_labels = std::find(names.begin(), names.end(), "labels") != names.end();
  out.describe_field("F_b", "1", "open volume fraction of the cell: canal and hull at the pose of this time, exactly clipped");
  out.describe_field("labels", "1", std::string("geometry label of the cell: ") + kGeometryLabelCodes);
  ApertureBuilder apertures(g, comm, canal.convex_pieces());  // canal cached, hull re-clipped
  std::vector<geo::ConvexPiece> hull_pieces;
  long snap = 0;
  double t_geometry = -1.0;  // time of the last geometry output
  auto write_geometry = [&](double t) {
    if (!want_Fb && !want_labels) return;
    t_geometry = t;
    hull_pieces.clear();
    hull->pieces_at(launch.state().x, launch.state().q, hull_pieces);
    const Apertures& ap = apertures.update(hull_pieces);
    io::Snapshot snapshot{snap++, t, {}, {}};
    if (want_Fb) snapshot.fields.push_back({"F_b", &ap.Fb});
    if (want_labels) snapshot.labels.push_back({"labels", &ap.label});
    out.write_snapshot(snapshot);
  };
  write_geometry(0.0);
  double next_out = interval, next_ts = 0.0;
  std::size_t written = 0;
  io::Progress progress(t_end, opt.progress);
  auto flush_samples = [&]() {
    const auto& S = launch.samples();
    for (; written < S.size(); ++written)
      if (S[written].t >= next_ts - 1e-12 || written + 1 == S.size()) {
        out.append_sample(sample_row(S[written]));
        next_ts = S[written].t + ts_interval;
      }
  };
  auto write_events = [&]() {
    std::vector<io::EventRow> rows;
    for (const auto& e : launch.events()) rows.push_back({e.t, motion::event_name(e.kind), e.value, e.description});
    out.write_events(rows);
    std::ofstream ev(opt.out_dir + "/" + (opt.stem.empty() ? c.name() : opt.stem) + ".events.csv");
    motion::write_events_csv(ev, launch.events());
  };
  // A stop before t_end that is not the launch's own (NaN, a signal): the output so far is kept,
  // marked with the state and the reason.
  auto stop = [&](const std::string& state, const std::string& reason, int code) {
    progress.finish();
    flush_samples();
    write_events();
    out.set_status(state, launch.time(), reason);
    out.close();
    std::cerr << "sidelaunch: run " << state << " at t = " << launch.time() << " s: " << reason
              << "; the output up to there is kept in " << out.h5_path() << "\n";
    return code;
  };
  while (!launch.finished() && launch.time() < t_end - 1e-12) {
    // Integrate in slices of at most 0.02 s of simulated time, so a signal is seen promptly.
    const double t_stop = std::min({t_end, next_out, launch.time() + 0.02});
    launch.run(t_stop, [] { return interrupted() != 0; });  // adaptive Cash–Karp steps (or a terminal event)
    if (!launch.failure().empty()) return stop("failed", launch.failure(), kExitNumerical);
    const RigidState& s = launch.state();
    if (!s.x.allFinite() || !s.v.allFinite() || !s.omega.allFinite() || !s.q.coeffs().allFinite())
      return stop("failed", "the body state is not finite (NaN/Inf)", kExitNumerical);
    flush_samples();
    if (launch.time() >= next_out - 1e-12) {
      write_geometry(launch.time());
      next_out += interval;
    }
    progress.update(launch.time(), static_cast<long>(launch.samples().size()), launch.samples().back().dt);
    if (const int sig = interrupted())
      return stop("interrupted", "signal " + std::to_string(sig), kExitInterrupted + sig);
  }
  progress.finish();
  flush_samples();
  if (launch.time() > t_geometry + 1e-12) write_geometry(launch.time());  // the pose where the run ended
  write_events();
  const motion::LaunchSummary sum = motion::summarise(launch, t_end);
  out.write_attribute("/status", "verdict", sum.ok() ? "launch ok" : "launch failed: " + motion::failure_reasons(sum));
  if (sum.reached_end)
    out.set_status("completed", launch.time(), "reached run.t_end");
  else
    out.set_status("stopped", launch.time(),
                   sum.risks.empty() ? "stopped early"
                                     : std::string("terminal event ") + motion::event_name(sum.risks.back().kind) + ": " +
                                           sum.risks.back().description);
  out.close();
  std::cout << motion::format_summary(sum, launch.events());
  std::cout << "sidelaunch: wrote " << out.h5_path() << ", " << out.xmf_path() << ", " << out.csv_path() << "\n";
  return sum.ok() ? kExitOk : kExitLaunchFailed;
}

}  // namespace sl
