// The free-surface flow of chapter 3 in the case's canal (quays, taluses, slopes as cut cells;
// the hull held at its start pose as a fixed solid): water from canal.h_w and water.boxes, time
// step by the CFL rule (3.20), fields p, u, v, w, F_s, F_b, labels at output times, a time
// series of the solver's health (δt, pressure iterations and residual, water volume, velocity,
// divergence) and the probes' pressures. Output times land on multiples of output.interval.
// Divergence, NaN, a collapsing δt and an unconverged pressure solve stop the run with the step
// and the cause (exit 4); what was written before stays, marked "failed".
#include "app/case_setup.hpp"
#include "app/exit_codes.hpp"
#include "app/interrupt.hpp"
#include "app/output_docs.hpp"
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

  out.set_timeseries_columns(fluid_columns(probes.size()));
  out.describe_field("p", "Pa", "pressure (gauge unless fluid.p0 > 0), cell centre");
  out.describe_field("u", "m/s", "velocity along x, averaged from the two x faces to the cell centre");
  out.describe_field("v", "m/s", "velocity along y, averaged from the two y faces to the cell centre");
  out.describe_field("w", "m/s", "velocity along z, averaged from the two z faces to the cell centre");
  out.describe_field("F_s", "1", "fluid fraction of the cell volume (VOF), 0 <= F_s <= F_b");
  out.describe_field("F_b", "1", "open volume fraction of the cell (canal and hull exactly clipped)");
  out.describe_field("geometry_labels", "1", std::string("geometry label: ") + kGeometryLabelCodes);
  out.describe_field("surface_labels", "1", std::string("free-surface label (thesis 3.2.1): ") + kSurfaceLabelCodes);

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
  long n_out = 1;  // the next output is at n_out * interval: output times land on the interval
  double next_ts = 0.0;
  io::Progress progress(t_end, opt.progress);
  auto stop = [&](const std::string& state, const std::string& cause, int code) {
    progress.finish();
    std::cerr << "sidelaunch: run " << state << " at step " << step << ", t = " << flow.time() << " s: " << cause
              << "; the output up to the last good step is kept\n";
    out.set_status(state, flow.time(), "step " + std::to_string(step) + ": " + cause);
    out.close();
    return code;
  };
  auto fail = [&](const std::string& cause) { return stop("failed", cause, kExitNumerical); };
  while (flow.time() < t_end - 1e-12) {
    // δt: the thesis' rule on the CFL number (3.20), bounded by the diffusive limit, the CFL
    // bound of the current velocity; the step is shortened to land on the next output time.
    dt = std::min({dt, 0.999 * dt_cfl, dt_diff});
    if (dt < dt_floor) return fail("the time step collapsed (δt = " + std::to_string(dt) + " s): the flow is diverging");
    const double t_out = std::min(t_end, static_cast<double>(n_out) * interval);
    const double dt_step = std::min(dt, t_out - flow.time());
    const bool lands = dt_step < dt;
    const FreeSurfaceStats st = flow.step(dt_step);
    if (lands) flow.set_time(t_out);  // exactly on the output time, not a sum of steps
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
    const double cfl_now = cfl_unit * dt_step;
    dt_cfl = cfl_unit > 0.0 ? cfl / cfl_unit : 1e300;
    if (cfl_now > 2.0) return fail("CFL number " + std::to_string(cfl_now) + " > 2: the velocity is blowing up");
    if (flow.time() >= next_ts - 1e-12 || flow.time() >= t_end - 1e-12) {
      std::vector<double> row = {flow.time(), dt_step, static_cast<double>(st.pressure.iterations), st.pressure.residual,
                                 st.volume, V0 > 0 ? (st.volume - V0) / V0 : 0.0, umax, st.max_divergence, st.min_Fs,
                                 st.max_excess};
      for (std::size_t i = 0; i < probes.size(); ++i) row.push_back(flow.probe_series(i).back());
      out.append_sample(row);
      next_ts = flow.time() + ts_interval;
    }
    if (flow.time() >= t_out - 1e-12) {
      snapshot();
      ++n_out;
    }
    progress.update(flow.time(), step, dt_step);
    if (const int sig = interrupted()) return stop("interrupted", "signal " + std::to_string(sig), kExitInterrupted + sig);
    // The controller sees the step it chose, not one shortened to meet an output time.
    dt = control.next(dt, cfl_unit * dt, dt_diff);
  }
  progress.finish();
  out.set_status("completed", flow.time(), "reached run.t_end");
  out.close();
  std::cout << "sidelaunch: fluid run of " << g.describe() << " to t = " << flow.time() << " s in " << step
            << " steps, water volume change " << (V0 > 0 ? (water_volume(g, comm, flow.vof()) - V0) / V0 : 0.0)
            << " (relative)\n";
  std::cout << "sidelaunch: wrote " << out.h5_path() << ", " << out.xmf_path() << ", " << out.csv_path() << "\n";
  return kExitOk;
}

}  // namespace sl
