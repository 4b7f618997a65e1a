// The launch of chapter 2 (phases 1-3, transitions, events; motion/launch.hpp) with the water's
// wrench from the exactly clipped submerged hull below the still-water level (Archimedes) plus a
// linear damping: the quick first estimate of a launch, without the flow solver. Writes the body
// time series (HDF5 /timeseries and CSV), the events, and the solid's F_b and labels (canal and
// hull at its pose) at every output time.
#include "app/case_setup.hpp"
#include "app/run_models.hpp"
#include "io/progress.hpp"
#include "motion/launch_report.hpp"
#include "solver/apertures_builder.hpp"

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
const std::vector<std::string> kColumns = {
    "t", "phase", "x_G", "y", "z", "q_w", "q_x", "q_y", "q_z", "v_x", "v_y", "v_z", "omega_x", "omega_y", "omega_z",
    "y_G_thesis", "z_G_thesis", "phi_G_thesis", "N", "W", "hydro_Fx", "hydro_Fy", "hydro_Fz", "hydro_Mx", "hydro_My",
    "hydro_Mz", "wind_Fx", "wind_Fy", "wind_Fz", "wind_Mx", "wind_My", "wind_Mz", "dt", "rk_evaluations",
    "left_chine_y", "left_chine_z", "right_chine_y", "right_chine_z"};
}  // namespace

int run_hydrostatic_launch(const config::Case& c, const RunOptions& opt, io::RunOutput& out) {
  const Grid g = make_grid(c);
  const Comm comm(g);
  const geo::Canal canal = make_canal(c, g);
  const std::unique_ptr<geo::Hull> hull = make_hull(c);
  const motion::HydrostaticWrench hydro(*hull, make_hydrostatic_params(c, canal));
  const motion::LaunchParams params = make_launch_params(c);
  motion::Launch launch(params, *hull, hydro, &canal);

  out.set_timeseries_columns(kColumns);
  const double t_end = c.f("run.t_end"), interval = c.f("output.interval");
  const double ts_interval = c.f("output.timeseries_interval");
  ApertureBuilder apertures(g, comm, canal.convex_pieces());  // canal cached, hull re-clipped
  std::vector<geo::ConvexPiece> hull_pieces;
  long snap = 0;
  auto write_geometry = [&](double t) {
    hull_pieces.clear();
    hull->pieces_at(launch.state().x, launch.state().q, hull_pieces);
    const Apertures& ap = apertures.update(hull_pieces);
    out.write_snapshot({snap++, t, {{"F_b", &ap.Fb}}, {{"labels", &ap.label}}});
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
  while (!launch.finished() && launch.time() < t_end - 1e-12) {
    const double t_stop = std::min(t_end, next_out);
    launch.run(t_stop);  // adaptive Cash–Karp steps up to the output time (or a terminal event)
    const RigidState& s = launch.state();
    if (!s.x.allFinite() || !s.v.allFinite() || !s.omega.allFinite()) {
      progress.finish();
      flush_samples();
      std::cerr << "sidelaunch: run failed at t = " << launch.time()
                << " s: the body state is not finite (NaN/Inf); the output up to the last good sample is kept\n";
      out.close();
      return 1;
    }
    flush_samples();
    if (launch.time() >= next_out - 1e-12) {
      write_geometry(launch.time());
      next_out += interval;
    }
    progress.update(launch.time(), static_cast<long>(launch.samples().size()), launch.samples().back().dt);
  }
  progress.finish();
  flush_samples();
  // events: CSV beside the time series
  {
    std::ofstream ev(opt.out_dir + "/" + (opt.stem.empty() ? c.name() : opt.stem) + ".events.csv");
    motion::write_events_csv(ev, launch.events());
  }
  out.close();
  std::cout << motion::format_summary(motion::summarise(launch), launch.events());
  std::cout << "sidelaunch: wrote " << out.h5_path() << ", " << out.xmf_path() << ", " << out.csv_path() << "\n";
  return 0;
}

}  // namespace sl
