// Case file → grid, canal (Figure A.2), box hull (Figure A.1), launch parameters (chapter 2,
// Appendix A), the forced motion, the flow's boundary and free-surface flow options (chapter 3).
#include "app/case_setup.hpp"

#include "config/forced_table.hpp"
#include "config/hull_case.hpp"
#include "motion/case_setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sl {

Grid make_grid(const config::Case& c) {
  auto axis = [&](const char* n, const char* lo, const char* hi, const char* r) {
    return Axis::stretched(static_cast<int>(c.i(n)), c.f(lo), c.f(hi), c.f(r));
  };
  return Grid(axis("grid.nx", "grid.x_lo", "grid.x_hi", "grid.stretch_x"),
              axis("grid.ny", "grid.y_lo", "grid.y_hi", "grid.stretch_y"),
              axis("grid.nz", "grid.z_lo", "grid.z_hi", "grid.stretch_z"));
}

namespace {
geo::CanalParams canal_params(const config::Case& c) {
  geo::CanalParams p;
  p.b_c = c.f("canal.b_c");
  p.h_lc = c.f("canal.h_lc");
  p.h_rc = c.f("canal.h_rc");
  p.b_lwt = c.f("canal.b_lwt");
  p.h_lwt = c.f("canal.h_lwt");
  p.b_rwt = c.f("canal.b_rwt");
  p.h_rwt = c.f("canal.h_rwt");
  p.h_w = c.f("canal.h_w");
  p.b_lk = c.f("canal.b_lk");
  p.h_lk = c.f("canal.h_lk");
  p.b_rk = c.f("canal.b_rk");
  p.h_rk = c.f("canal.h_rk");
  p.b_rkt = c.f("canal.b_rkt");
  p.h_rkt = c.f("canal.h_rkt");
  return p;
}

geo::BoxHullParams hull_params(const config::Case& c) {
  geo::BoxHullParams h;
  h.l_v = c.f("vessel.l_v");
  h.b_v = c.f("vessel.b_v");
  h.h_v = c.f("vessel.h_v");
  h.KG = c.f("vessel.KG");
  h.IG = c.f("vessel.IG");
  h.JG = c.f("vessel.JG");
  return h;
}
}  // namespace

geo::Canal make_canal(const config::Case& c, const Grid& g) {
  geo::CanalParams p = canal_params(c);
  const double pad = 1.0;  // m beyond the grid's outer ghost faces
  p.x_lo = g.x().face(-Grid::ng) - pad;
  p.x_hi = g.x().face(g.nx() + Grid::ng) + pad;
  p.y_lo = std::min(g.y().face(-Grid::ng), -p.b_lk) - pad;
  p.y_hi = std::max(g.y().face(g.ny() + Grid::ng), p.b_c + p.b_rkt + p.b_rk) + pad;
  p.z_floor = g.z().face(-Grid::ng) - pad;
  return geo::Canal(p);
}

std::unique_ptr<geo::Hull> make_hull(const config::Case& c) { return config::hull_from_case(c); }

motion::LaunchParams make_launch_params(const config::Case& c) {
  motion::VesselMass vm;
  vm.mass = c.f("vessel.m");
  vm.i_x = c.f("vessel.i_x");
  vm.i_y = c.f("vessel.i_y");
  vm.i_z = c.f("vessel.i_z");
  motion::SleighParams sl_p;
  sl_p.b_s = c.f("sleigh.b_s");
  // G starts Z0 above the slope: the sleigh height under the keel is Z0 − KG (Appendix A; the
  // derived default of initial.Z0 is KG + h_s, config/ refuses Z0 < KG).
  sl_p.h_s = c.f("initial.Z0") - c.f("vessel.KG");
  motion::LaunchParams p = motion::make_launch_params(hull_params(c), canal_params(c), vm, sl_p, c.f("sleigh.V"),
                                                      c.f("initial.beta"), c.f("initial.Y0"));
  p.alpha = c.f("sleigh.alpha");
  p.constant_slide_velocity = c.s("sleigh.mode") == "constant-speed";
  p.mu_M = c.f("sleigh.mu_M");
  p.wind.speed = c.f("wind.speed");
  p.wind.gamma_a = c.f("wind.gamma_a");
  p.wind.gamma_b = c.f("wind.gamma_b");
  p.wind.c_D = c.f("wind.c_D");
  p.wind.rho_air = c.f("wind.rho_air");
  p.wind.on_quay = c.b("wind.on_slope");
  p.gravity = c.f("fluid.g");
  p.heel_limit = c.f("run.heel_limit");
  p.rk.tol_abs = c.f("numerics.rk_tol");
  p.rk.tol_rel = c.f("numerics.rk_tol");
  p.dt0 = c.f("numerics.dt_initial");
  p.dt_max = std::min(c.f("numerics.dt_max"), 2e-3);  // event resolution of the explicit launch model
  // the velocity coupling of the coupled model (motion/coupling.hpp)
  const std::string& cm = c.s("numerics.coupling");
  p.coupling.method = cm == "relaxed" ? motion::CouplingMethod::relaxed
                      : cm == "aitken" ? motion::CouplingMethod::aitken
                                       : motion::CouplingMethod::quasi_simultaneous;
  p.coupling.omega0 = c.f("numerics.omega");
  p.coupling.tol = c.f("numerics.coupling_tol");
  p.coupling.max_iter = static_cast<int>(c.i("numerics.coupling_max_iter"));
  // a free start (initial.start = "free"): at rest at initial.G, heel initial.beta, phase 3
  if (c.s("initial.start") == "free") {
    const std::vector<double>& G = c.list("initial.G");
    p.start_free = true;
    p.free_start = RigidState{};
    p.free_start.x = Vec3(0.0, G[0], G[1]);
    p.free_start.q = Quat(Eigen::AngleAxisd(-c.f("initial.beta"), Vec3::UnitX()));  // φ toward the water (thesis_frame.hpp)
  }
  return p;
}

motion::HydrostaticParams make_hydrostatic_params(const config::Case& c, const geo::Canal& canal) {
  motion::HydrostaticParams hp;
  hp.rho = c.f("fluid.rho");
  hp.gravity = c.f("fluid.g");
  hp.z_water = canal.water_level();
  const std::vector<double>& d = c.list("run.damping");
  for (int i = 0; i < 6; ++i) hp.damping(i, i) = d[static_cast<std::size_t>(i)];
  hp.damping_volume = c.f("vessel.m") / hp.rho;  // in full at the floating displacement
  return hp;
}

FluidProps make_fluid(const config::Case& c) {
  FluidProps f;
  f.rho = c.f("fluid.rho");
  f.nu = c.f("fluid.nu");
  f.g = Vec3(0.0, 0.0, -c.f("fluid.g"));
  return f;
}

FreeSurfaceOptions make_free_surface_options(const config::Case& c) {
  FreeSurfaceOptions o;
  const std::string& conv = c.s("numerics.convection");
  o.momentum.convection = conv == "upwind" ? Convection::Upwind : (conv == "central" ? Convection::Central : Convection::Blend);
  o.momentum.beta = c.f("numerics.blend");
  o.pressure_solver = c.s("numerics.pressure_solver");
  o.pressure.rel_tol = c.f("numerics.pressure_tol");
  o.pressure.max_iterations = static_cast<int>(c.i("numerics.pressure_max_iter"));
  o.p0 = c.f("fluid.p0");
  o.sigma = c.f("fluid.sigma");
  // canal ends: damping zones (absorb.*; x only in 3D, where the grid has an x extent)
  const std::vector<double>& ax = c.list("absorb.x");
  const std::vector<double>& ay = c.list("absorb.y");
  if (c.i("grid.nx") > 1) o.sponge.length[0] = {ax[0], ax[1]};
  o.sponge.length[1] = {ay[0], ay[1]};
  o.sponge.rate = c.f("absorb.rate");
  o.pressure_filter = c.b("numerics.pressure_filter");
  // a moving hull's slivers of cut cells: the momentum rate of a control volume under 5 % open
  // is that of a 5 % one (MomentumOptions::min_cv_fraction)
  // and their sliver faces' velocities are not extrapolated onto open dry faces; the hull
  // wrench does not read the pressure of cells under 10 % open (FreeSurfaceOptions::wrench_min_Fb)
  if (c.s("run.model") == "forced" || c.s("run.model") == "coupled") {
    o.momentum.min_cv_fraction = 0.05;
    o.extrapolation_min_aperture = 0.05;
    o.wrench_min_Fb = 0.1;
  }
  // the coupled step's loop: its solves to 1e-7, the last finished to numerics.pressure_tol
  if (c.s("run.model") == "coupled") o.coupling_rel_tol = 1e-7;
  // (2.49) on the canal's cut walls and the hull, as on the domain sides (make_flow_boundary)
  const bool free_slip = c.s("canal.walls") == "free_slip";
  o.momentum.free_slip_solids = free_slip;
  o.momentum.no_slip_cut_walls = !free_slip;
  return o;
}

FlowBoundary make_flow_boundary(const config::Case& c, const Grid& g) {
  FlowBoundary b = FlowBoundary::walls(g);
  if (c.s("canal.walls") == "free_slip")
    for (SideBc& side : b.side)
      if (side.kind != SideKind::Periodic) side.kind = SideKind::FreeSlip;
  return b;
}

motion::ForcedMotionSpec make_forced_spec(const config::Case& c) {
  using Kind = motion::ForcedMotionSpec::Kind;
  motion::ForcedMotionSpec sp;
  const std::string& kind = c.s("forced.kind");
  sp.kind = kind == "constant" ? Kind::Constant : (kind == "table" ? Kind::Table : Kind::Harmonic);
  auto vec3 = [&](const char* k) {
    const std::vector<double>& l = c.list(k);
    return Vec3(l[0], l[1], l[2]);
  };
  auto six = [&](const char* k) {
    const std::vector<double>& l = c.list(k);
    std::array<double, 6> a{};
    std::copy(l.begin(), l.end(), a.begin());
    return a;
  };
  sp.velocity = vec3("forced.velocity");
  sp.omega = vec3("forced.omega");
  sp.amplitude = six("forced.amplitude");
  sp.period = six("forced.period");
  sp.phase = six("forced.phase");
  sp.ramp = c.f("forced.ramp");
  if (sp.kind == Kind::Table) {
    // config/ checked the file and made its path absolute when the case was loaded.
    config::ForcedTable t = config::read_forced_table(c.s("forced.table"));
    if (!t.ok()) {
      const config::TableProblem& p = t.problems.front();
      throw std::runtime_error("forced.table '" + c.s("forced.table") + "'" +
                               (p.line > 0 ? ":" + std::to_string(p.line) : std::string()) + ": " + p.message);
    }
    sp.table = std::move(t.rows);
  }
  return sp;
}

RigidState start_state(const motion::LaunchParams& p) {
  return p.start_free ? p.free_start : motion::Launch::initial_state(p);
}

// The case's water (canal.h_w when water.fill_canal, and water.boxes) into the flow's VOF,
// exactly clipped against the flow's solid.
void fill_case_water(const config::Case& c, const Grid& g, const geo::Canal& canal, FreeSurfaceFlow& flow) {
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
  fill_water_boxes(g, flow.apertures(), water, flow.solid_pieces(), flow.vof());
}

std::vector<std::string> placement_errors(const config::Case& c) {
  std::vector<std::string> out;
  const Grid g = make_grid(c);
  const geo::Canal canal = make_canal(c, g);
  const std::unique_ptr<geo::Hull> hull = make_hull(c);
  const RigidState s = start_state(make_launch_params(c));
  std::vector<geo::ConvexPiece> hp;
  hull->pieces_at(s.x, s.q, hp);
  // The same exact overlap as the launch's contact events, with a tolerance of 1e-9 of the hull:
  // a hull resting on its sleigh touches nothing.
  double overlap = 0.0;
  Vec3 where = Vec3::Zero();
  for (const geo::Overlap& o : geo::overlaps(hp, canal.convex_pieces(), 1e-9 * hull->volume())) {
    where = (overlap * where + o.volume * o.centroid) / (overlap + o.volume);
    overlap += o.volume;
  }
  if (overlap > 0.0) {
    char b[320];
    std::snprintf(b, sizeof b,
                  "initial.Y0 = %g m, initial.Z0 = %g m, initial.beta = %g rad: the hull at its start pose cuts "
                  "into the quay or slope (%.3g m3 of the hull inside the canal's solid, around y = %.3f m, "
                  "z = %.3f m)",
                  c.f("initial.Y0"), c.f("initial.Z0"), c.f("initial.beta"), overlap, where.y(), where.z());
    out.emplace_back(b);
  }
  return out;
}

}  // namespace sl
