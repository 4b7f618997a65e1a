// The free-surface flow of chapter 3 in the case's canal (quays, taluses, slopes as cut cells),
// with the hull either held at its start pose (run.model = "fluid") or moved by a prescribed
// motion (run.model = "forced", [forced]): water from canal.h_w and water.boxes, the time step by
// the CFL rule (3.20), the diffusive limit and, for a moving hull, at most half a cell of hull
// motion per step; fields at output times (on multiples of output.interval); a time series of
// the solver's health (δt, pressure iterations and residual, water volume, velocity, divergence),
// the probes' pressures and, for a moving hull, its pose and the pressure wrench (2.46)–(2.47),
// raw and median-filtered, in the internal and the thesis frame. A harmonic forced run ends with
// the added-mass and damping coefficients fitted over whole periods after the transient.
// Divergence, NaN, a collapsing δt and an unconverged pressure solve stop the run with the step
// and the cause (exit 4); what was written before stays, marked "failed".
#include "app/case_setup.hpp"
#include "app/exit_codes.hpp"
#include "app/interrupt.hpp"
#include "app/output_docs.hpp"
#include "app/run_models.hpp"
#include "io/progress.hpp"
#include "motion/harmonic_fit.hpp"
#include "motion/hydrostatic.hpp"
#include "motion/thesis_frame.hpp"
#include "solver/apertures.hpp"
#include "solver/flow/cfl.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

namespace sl {

namespace {

// G at y0 (x = 0), upright, at the draft where ρ g ∇ = m g in the canal's still water: bisection
// on the exactly clipped submerged volume (monotone in z_G).
RigidState floating_start(const config::Case& c, const geo::Hull& hull, double z_water) {
  const double target = c.f("vessel.m") / c.f("fluid.rho");
  const geo::Aabb b = hull.body_bounds();
  RigidState s;
  s.x = Vec3(0.0, c.f("forced.y0"), 0.0);
  double lo = z_water - b.hi.z(), hi = z_water - b.lo.z();  // deck at the level .. keel at the level
  for (int it = 0; it < 200 && hi - lo > 1e-14 * (1.0 + std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    s.x.z() = mid;
    if (hull.cut_at(s.x, s.q, z_water, true).volume > target) lo = mid; else hi = mid;
  }
  s.x.z() = 0.5 * (lo + hi);
  return s;
}

const char* kDofNames[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

}  // namespace

int run_fluid(const config::Case& c, const RunOptions& opt, io::RunOutput& out) {
  const bool forced = c.s("run.model") == "forced";
  const Grid g = make_grid(c);
  const Comm comm(g);
  const geo::Canal canal = make_canal(c, g);
  const std::unique_ptr<geo::Hull> hull = make_hull(c);
  const motion::LaunchParams lp = make_launch_params(c);
  const RigidState start = forced && c.s("forced.start") == "floating" ? floating_start(c, *hull, canal.water_level())
                                                                       : motion::Launch::initial_state(lp);
  std::optional<motion::ForcedMotion> motion;
  if (forced) motion.emplace(make_forced_spec(c), start);

  // The flow: a fixed solid (canal and the hull at its start pose) or the canal with a moving
  // hull whose apertures the flow re-clips around it every step.
  std::vector<geo::ConvexPiece> fixed_pieces;
  Apertures fixed_ap;
  std::unique_ptr<FreeSurfaceFlow> flow_ptr;
  const FlowBoundary bc = make_flow_boundary(c, g);
  if (forced) {
    flow_ptr = std::make_unique<FreeSurfaceFlow>(g, comm, canal.convex_pieces(),
                                                 MovingBody{hull->body_pieces(), hull->body_piece_vertices()}, start, bc,
                                                 make_fluid(c), make_free_surface_options(c));
  } else {
    fixed_pieces = canal.convex_pieces();
    hull->pieces_at(start.x, start.q, fixed_pieces);
    fixed_ap = Apertures(g);
    compute_apertures(g, comm, fixed_pieces, fixed_ap);
    flow_ptr = std::make_unique<FreeSurfaceFlow>(g, comm, fixed_ap, bc, make_fluid(c), make_free_surface_options(c));
    flow_ptr->vof().pieces = &fixed_pieces;
  }
  FreeSurfaceFlow& flow = *flow_ptr;
  const Apertures& ap = flow.apertures();
  const std::vector<geo::ConvexPiece>& pieces = forced ? flow.solid_pieces() : fixed_pieces;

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

  // In 2D the grid holds a slice of the hull (the x cell); its wrench is scaled to the whole
  // hull length (strip theory), so that it compares with the 3D hull and the hydrostatics.
  const geo::Aabb hb = hull->body_bounds();
  const double slice = g.x().hi() - g.x().lo();
  const double scale = g.is_2d() ? std::max(1.0, (hb.hi.x() - hb.lo.x()) / slice) : 1.0;

  out.set_timeseries_columns(forced ? forced_columns(probes.size()) : fluid_columns(probes.size()));
  out.describe_field("p", "Pa", "pressure (gauge unless fluid.p0 > 0), cell centre");
  out.describe_field("u", "m/s", "velocity along x, averaged from the two x faces to the cell centre");
  out.describe_field("v", "m/s", "velocity along y, averaged from the two y faces to the cell centre");
  out.describe_field("w", "m/s", "velocity along z, averaged from the two z faces to the cell centre");
  out.describe_field("F_s", "1", "fluid fraction of the cell volume (VOF), 0 <= F_s <= F_b");
  out.describe_field("F_b", "1", "open volume fraction of the cell (canal and hull exactly clipped, at the hull's pose)");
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
  // the forced run's wrench history for the harmonic fit (every step)
  std::vector<double> fit_t;
  std::array<std::vector<double>, 6> fit_f;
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
    // bound of the current velocity and the hull's motion (half a cell); the step is shortened
    // to land on the next output time.
    dt = std::min({dt, 0.999 * dt_cfl, dt_diff});
    if (forced) {
      const double t = flow.time();
      dt = std::min({dt, flow.body_dt(motion->at(t)), flow.body_dt(motion->at(t + dt))});
    }
    if (dt < dt_floor) return fail("the time step collapsed (δt = " + std::to_string(dt) + " s): the flow is diverging");
    // The steps up to the next output time are made equal (the remaining interval over the
    // number of steps of at most δt it needs) rather than the last one shortened: a moving
    // hull's velocity enters as its mean over the step, so a short step followed by a long one
    // is a false acceleration and a pressure spike.
    const double t_out = std::min(t_end, static_cast<double>(n_out) * interval);
    const double remain = t_out - flow.time();
    const double n_steps = std::max(1.0, std::ceil(remain / dt - 1e-9));
    const double dt_step = n_steps == 1.0 ? remain : remain / n_steps;
    const bool lands = n_steps == 1.0;
    const FreeSurfaceStats st = forced ? flow.step(dt_step, motion->at(flow.time() + dt_step)) : flow.step(dt_step);
    if (lands) flow.set_time(t_out);  // exactly on the output time, not a sum of steps
    ++step;
    const double umax = flow.max_wet_velocity();
    if (!std::isfinite(umax) || !std::isfinite(st.pressure.residual) || !std::isfinite(st.volume) ||
        !std::isfinite(st.wrench.raw.force.norm()) || !std::isfinite(st.wrench.raw.torque.norm()))
      return fail("NaN or Inf in the velocity, the pressure or the hull wrench");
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
    Wrench raw = st.wrench.raw, filt = st.wrench.filtered;
    raw.force *= scale;
    raw.torque *= scale;
    filt.force *= scale;
    filt.torque *= scale;
    if (forced) {
      fit_t.push_back(flow.time());
      for (int d = 0; d < 3; ++d) {
        fit_f[static_cast<std::size_t>(d)].push_back(filt.force[d]);
        fit_f[static_cast<std::size_t>(d + 3)].push_back(filt.torque[d]);
      }
    }
    if (flow.time() >= next_ts - 1e-12 || flow.time() >= t_end - 1e-12) {
      std::vector<double> row = {flow.time(), dt_step, static_cast<double>(st.pressure.iterations), st.pressure.residual,
                                 st.volume, V0 > 0 ? (st.volume - V0) / V0 : 0.0, umax, st.max_divergence, st.min_Fs,
                                 st.max_excess};
      for (std::size_t i = 0; i < probes.size(); ++i) row.push_back(flow.probe_series(i).back());
      if (forced) {
        const RigidState& b = flow.body();
        for (double x : {b.x.x(), b.x.y(), b.x.z(), motion::thesis_heel(b.q), b.v.x(), b.v.y(), b.v.z(), b.omega.x(),
                         b.omega.y(), b.omega.z()})
          row.push_back(x);
        for (const Wrench* w : {&raw, &filt}) {
          for (int d = 0; d < 3; ++d) row.push_back(w->force[d]);
          for (int d = 0; d < 3; ++d) row.push_back(w->torque[d]);
          const motion::PlanarLoads pl = motion::to_thesis(*w);
          row.push_back(pl.R_y);
          row.push_back(pl.R_z);
          row.push_back(pl.M_x);
        }
        row.push_back(st.wrench.wetted_area * scale);
        row.push_back(static_cast<double>(st.reclipped_cells));
        row.push_back(static_cast<double>(st.pockets));
      }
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

  // Added mass and damping of each harmonically forced degree of freedom: F = −m_a ξ̈ − b ξ̇ − c ξ
  // + F0 fitted over the whole periods after forced.fit_skip, with the restoring c from the
  // hydrostatics of the hull at its start pose (central difference of ρ g ∇ and its moment).
  if (forced && c.s("forced.kind") == "harmonic") {
    const motion::ForcedMotionSpec& sp = motion->spec();
    const motion::HydrostaticWrench hw(*hull, make_hydrostatic_params(c, canal));
    for (std::size_t d = 0; d < 6; ++d) {
      const double a = sp.amplitude[d];
      if (a == 0.0) continue;
      const double eps = 1e-4 * (d < 3 ? std::max(1e-3, hb.hi.z() - hb.lo.z()) : 1.0);
      auto displaced = [&](double x) {
        RigidState r = start;
        if (d < 3) r.x[static_cast<int>(d)] += x;
        else r.q = Quat(Eigen::AngleAxisd(x, Vec3::Unit(static_cast<int>(d - 3)))) * start.q;
        return r;
      };
      auto component = [&](const Wrench& w) { return d < 3 ? w.force[static_cast<int>(d)] : w.torque[static_cast<int>(d - 3)]; };
      const double restoring = -(component(hw(displaced(eps))) - component(hw(displaced(-eps)))) / (2.0 * eps);
      std::ostringstream m;
      try {
        const motion::HarmonicFit f =
            motion::fit_harmonic(fit_t, fit_f[d], a, sp.period[d], sp.phase[d], restoring, c.f("forced.fit_skip"));
        const bool lin = d < 3;
        m << "added_mass " << f.added_mass << (lin ? " kg" : " kg m^2") << ", damping " << f.damping
          << (lin ? " kg/s" : " kg m^2/s") << ", restoring " << restoring << (lin ? " N/m" : " N m/rad") << ", over "
          << f.periods << " periods from t = " << f.t_from << " to " << f.t_to << " s, rms residual " << f.rms_residual;
        std::cout << "sidelaunch: forced " << kDofNames[d] << ": " << m.str() << "\n";
      } catch (const std::exception& e) {
        m << "not fitted: " << e.what();
        std::cerr << "sidelaunch: forced " << kDofNames[d] << " " << m.str() << "\n";
      }
      out.write_attribute("/timeseries", std::string("fit_") + kDofNames[d], m.str());
    }
  }
  out.set_status("completed", flow.time(), "reached run.t_end");
  out.close();
  std::cout << "sidelaunch: " << (forced ? "forced" : "fluid") << " run of " << g.describe() << " to t = " << flow.time()
            << " s in " << step << " steps, water volume change "
            << (V0 > 0 ? (water_volume(g, comm, flow.vof()) - V0) / V0 : 0.0) << " (relative)\n";
  std::cout << "sidelaunch: wrote " << out.h5_path() << ", " << out.xmf_path() << ", " << out.csv_path() << "\n";
  return kExitOk;
}

}  // namespace sl
