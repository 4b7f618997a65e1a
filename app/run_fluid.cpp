// The free-surface flow of chapter 3 in the case's canal (quays, taluses, slopes as cut cells;
// the hull held at its start pose as a fixed solid): water from canal.h_w and water.boxes, time
// step by the CFL rule (3.20), fields p, u, v, w, F_s, F_b, labels at output times, a time
// series of the solver's health (δt, pressure iterations and residual, water volume, velocity,
// divergence) and the probes' pressures. Divergence, NaN and a collapsing δt stop the run with the
// step and the cause; what was written before stays.
#include "app/case_setup.hpp"
#include "app/run_models.hpp"
#include "io/progress.hpp"
#include "solver/apertures.hpp"
#include "solver/flow/cfl.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

namespace sl {

int run_fluid(const config::Case& c, const RunOptions& opt, io::RunOutput& out) {
  const Grid g = make_grid(c);
  const Comm comm(g);
  const geo::Canal canal = make_canal(c, g);
  const std::unique_ptr<geo::Hull> hull = make_hull(c);
  const motion::LaunchParams lp = make_launch_params(c);
  const RigidState start = motion::Launch::initial_state(lp);

  std::vector<geo::ConvexPiece> pieces = canal.convex_pieces();
  hull->pieces_at(start.x, start.q, pieces);
  Apertures ap(g);
  compute_apertures(g, comm, pieces, ap);

  FreeSurfaceFlow flow(g, comm, ap, FlowBoundary::walls(g), make_fluid(c), make_free_surface_options(c));
  flow.vof().pieces = &pieces;
  std::vector<geo::Aabb> water;
  const double big = 1e3;
  if (c.b("water.fill_canal")) {
    geo::Aabb below;
    below.lo = Vec3(-big, -big, -big);
    below.hi = Vec3(big, big, canal.water_level());
    water.push_back(below);
  }
  for (const auto& b : c.vecs("water.boxes")) {
    geo::Aabb box;
    box.lo = Vec3(b[0], b[2], b[4]);
    box.hi = Vec3(b[1], b[3], b[5]);
    water.push_back(box);
  }
  fill_water_boxes(g, ap, water, pieces, flow.vof());
  flow.initialise();
  const auto& probes = c.vecs("probes.points");
  for (std::size_t i = 0; i < probes.size(); ++i)
    flow.add_probe({"probe" + std::to_string(i), Vec3(probes[i][0], probes[i][1], probes[i][2])});

  std::vector<std::string> cols = {"t", "dt", "pressure_iterations", "pressure_residual", "water_volume",
                                   "volume_error_rel", "max_velocity", "max_divergence", "min_F_s", "max_F_s_excess"};
  for (std::size_t i = 0; i < probes.size(); ++i) cols.push_back("p_probe" + std::to_string(i));
  out.set_timeseries_columns(cols);

  const auto& names = c.strings("output.fields");
  auto want = [&](const char* n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  const FlowState& s = flow.state();
  long step = 0;
  auto snapshot = [&]() {
    io::Snapshot snap{step, flow.time(), {}, {}};
    if (want("p")) snap.fields.push_back({"p", &s.p});
    if (want("u")) snap.fields.push_back({"u", &s.u});
    if (want("v")) snap.fields.push_back({"v", &s.v});
    if (want("w")) snap.fields.push_back({"w", &s.w});
    if (want("F_s")) snap.fields.push_back({"F_s", &flow.vof().Fs});
    if (want("F_b")) snap.fields.push_back({"F_b", &ap.Fb});
    if (want("labels")) {
      snap.labels.push_back({"geometry_labels", &ap.label});
      snap.labels.push_back({"surface_labels", &flow.vof().cell_label});
    }
    out.write_snapshot(snap);
  };
  snapshot();

  const double V0 = water_volume(g, comm, flow.vof());
  const double t_end = c.f("run.t_end"), interval = c.f("output.interval"), ts_interval = c.f("output.timeseries_interval");
  const double cfl = c.f("numerics.cfl");
  TimeStepControl control;
  control.cfl_max = cfl;
  control.cfl_small = 0.4 * cfl;
  control.dt_max = c.f("numerics.dt_max");
  const double dt_floor = 1e-9 * std::max(control.dt_max, 1e-12);
  const double dt_diff = diffusive_dt_limit(g, c.f("fluid.nu"));
  double dt = std::min({c.f("numerics.dt_initial"), control.dt_max, dt_diff});
  double dt_cfl = flow.cfl_dt(cfl);  // largest δt with CFL (3.20) <= cfl for the current velocity
  double next_out = interval, next_ts = 0.0;
  io::Progress progress(t_end, opt.progress);
  auto fail = [&](const std::string& cause) {
    progress.finish();
    std::cerr << "sidelaunch: run failed at step " << step << ", t = " << flow.time() << " s: " << cause
              << "; the output up to the last good step is kept\n";
    out.close();
    return 1;
  };
  while (flow.time() < t_end - 1e-12) {
    // δt: the thesis' rule on the CFL number (3.20), bounded by the diffusive limit, the CFL
    // bound of the current velocity, and the next output time
    dt = std::min({dt, 0.999 * dt_cfl, dt_diff});
    dt = std::min(dt, t_end - flow.time());
    if (dt < dt_floor) return fail("the time step collapsed (δt = " + std::to_string(dt) + " s): the flow is diverging");
    const FreeSurfaceStats st = flow.step(dt);
    ++step;
    const double umax = flow.max_wet_velocity();
    if (!std::isfinite(umax) || !std::isfinite(st.pressure.residual) || !std::isfinite(st.volume))
      return fail("NaN or Inf in the velocity or pressure");
    if (!st.pressure.converged) {
      std::ostringstream m;
      m << "the pressure solver (" << c.s("numerics.pressure_solver") << ") did not converge: residual "
        << st.pressure.residual << " after " << st.pressure.iterations << " iterations";
      return fail(m.str());
    }
    const double cfl_unit = cfl_number(g, comm, s, 1.0);  // CFL (3.20) is linear in δt
    const double cfl_now = cfl_unit * dt;
    dt_cfl = cfl_unit > 0.0 ? cfl / cfl_unit : 1e300;
    if (cfl_now > 2.0) return fail("CFL number " + std::to_string(cfl_now) + " > 2: the velocity is blowing up");
    if (flow.time() >= next_ts - 1e-12 || flow.time() >= t_end - 1e-12) {
      std::vector<double> row = {flow.time(), dt, static_cast<double>(st.pressure.iterations), st.pressure.residual,
                                 st.volume, V0 > 0 ? (st.volume - V0) / V0 : 0.0, umax, st.max_divergence, st.min_Fs,
                                 st.max_excess};
      for (std::size_t i = 0; i < probes.size(); ++i) row.push_back(flow.probe_series(i).back());
      out.append_sample(row);
      next_ts = flow.time() + ts_interval;
    }
    if (flow.time() >= next_out - 1e-12 || flow.time() >= t_end - 1e-12) {
      snapshot();
      next_out += interval;
    }
    progress.update(flow.time(), step, dt);
    dt = control.next(dt, cfl_now, dt_diff);
  }
  progress.finish();
  out.close();
  std::cout << "sidelaunch: fluid run of " << g.describe() << " to t = " << flow.time() << " s in " << step
            << " steps, water volume change " << (V0 > 0 ? (water_volume(g, comm, flow.vof()) - V0) / V0 : 0.0)
            << " (relative)\n";
  std::cout << "sidelaunch: wrote " << out.h5_path() << ", " << out.xmf_path() << ", " << out.csv_path() << "\n";
  return 0;
}

}  // namespace sl
