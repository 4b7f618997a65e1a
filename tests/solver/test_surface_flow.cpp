// Free-surface flow tests (thesis 3.2.1–3.2.3, (2.50), (3.14)): still water in the Appendix A
// canal with quay, talus and slope cut cells stays at rest with a hydrostatic pressure; the
// ghost-fluid Dirichlet condition works with every pressure solver; probes record a series.
#include "geometry/canal.hpp"
#include "solver/flow/open_apertures.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace sl {
namespace {

// Table A.2 canal with a left underwater talus (0.2 × 0.1 m) and a right talus rising from the
// bottom through the waterline to the right quay's top (0.3 m wide): the interface crosses the
// right talus' sloped cut cells and meets the left quay wall; the slipway slope cuts dry cells.
geo::CanalParams canal_params() {
  geo::CanalParams c;
  c.b_lwt = 0.2;
  c.h_lwt = 0.1;
  c.b_rwt = 0.3;
  c.h_rwt = c.h_rc;
  c.x_lo = -5;
  c.x_hi = 5;
  c.y_lo = -2;
  c.y_hi = 4;
  c.z_floor = -1;
  return c;
}

struct StillResult {
  double max_u = 0.0, max_p_err = 0.0, vol_err = 0.0;
  int steps = 0;
  std::size_t cut_interface_cells = 0;
};

StillResult still_water(int nx, const std::string& solver, double t_end, double dt) {
  const geo::CanalParams cp = canal_params();
  const geo::Canal canal(cp);
  std::vector<geo::ConvexPiece> pieces;
  canal.pieces(pieces);
  // stretched axes: no face lines up with the profile corners or the water level
  Grid g(Axis::uniform(nx, -0.15, 0.15), Axis::stretched(60, -0.3, 1.8, 1.011), Axis::stretched(22, -0.246, 0.1, 0.97));
  Comm comm(g);
  Apertures ap(g);
  compute_apertures(g, comm, pieces, ap);
  FluidProps fluid;
  FreeSurfaceOptions opt;
  opt.pressure_solver = solver;
  opt.pressure.rel_tol = 1e-13;
  FreeSurfaceFlow flow(g, comm, ap, FlowBoundary::walls(g), fluid, opt);
  const double level = cp.h_w - cp.h_lc;
  flow.vof().pieces = &pieces;
  fill_water_level(g, ap, level, pieces, flow.vof());
  flow.initialise();
  flow.add_probe({"bottom", Vec3(0.0, 0.75, -0.2)});
  StillResult r;
  r.cut_interface_cells = static_cast<std::size_t>(comm.sum_cells([&](int i, int j, int k) {
    const double F = flow.vof().Fs(i, j, k), Fb = ap.Fb(i, j, k);
    return (Fb < 1.0 - 1e-9 && Fb > 0.0 && F > 1e-9 * Fb && F < (1.0 - 1e-9) * Fb) ? 1.0 : 0.0;
  }));
  const double V0 = water_volume(g, comm, flow.vof());
  const double pref = fluid.rho * 9.81 * cp.h_w;
  while (flow.time() < t_end - 1e-12) {
    flow.step(dt);
    ++r.steps;
    r.max_u = std::max(r.max_u, flow.max_wet_velocity());
  }
  const LabelField& pc = flow.pressure_cells();
  r.max_p_err = comm.max_cells([&](int i, int j, int k) {
    if (!pc(i, j, k)) return 0.0;
    const double exact = fluid.rho * 9.81 * (level - g.z().centre(k));
    return std::abs(flow.state().p(i, j, k) - exact) / pref;
  });
  r.vol_err = std::abs(water_volume(g, comm, flow.vof()) - V0) / V0;
  EXPECT_EQ(flow.probe_stats(0).count, r.steps);
  EXPECT_NEAR(flow.probe_stats(0).last, fluid.rho * 9.81 * (level + 0.2), 1e-8 * pref);
  return r;
}

TEST(SurfaceFlow, StillWaterCanal2D) {
  // Must-show 1: 2 s at δt = 0.01 s. The discrete hydrostatic state is an exact solution of the
  // scheme (level PLIC planes through the cut cells, θ exact), so velocities stay at solver
  // round-off: bounds 1e-8 m/s and 1e-10 relative pressure error (issue 4).
  const StillResult r = still_water(1, "mgpcg", 2.0, 0.01);
  std::printf("still water 2D: %d steps, max|u| %.3e m/s, max p error %.3e (rel), volume %.3e, cut interface cells %zu\n",
              r.steps, r.max_u, r.max_p_err, r.vol_err, r.cut_interface_cells);
  EXPECT_GT(r.cut_interface_cells, 0u);
  EXPECT_LE(r.max_u, 1e-8);
  EXPECT_LE(r.max_p_err, 1e-10);
  EXPECT_LE(r.vol_err, 1e-12);
}

TEST(SurfaceFlow, StillWaterCanal3D) {
  const StillResult r = still_water(3, "mgpcg", 2.0, 0.02);
  std::printf("still water 3D: %d steps, max|u| %.3e m/s, max p error %.3e (rel), volume %.3e, cut interface cells %zu\n",
              r.steps, r.max_u, r.max_p_err, r.vol_err, r.cut_interface_cells);
  EXPECT_GT(r.cut_interface_cells, 0u);
  EXPECT_LE(r.max_u, 1e-8);
  EXPECT_LE(r.max_p_err, 1e-10);
  EXPECT_LE(r.vol_err, 1e-12);
}

TEST(SurfaceFlow, StillWaterEverySolver) {
  // the ghost-fluid Dirichlet rows are plain SPD rows: every registered solver must give the
  // hydrostatic state (0.2 s; the solver tolerance 1e-13 bounds the error)
  for (const std::string& s : pressure_solver_names()) {
    const StillResult r = still_water(1, s, 0.2, 0.01);
    std::printf("still water 2D with %s: max|u| %.3e, p error %.3e\n", s.c_str(), r.max_u, r.max_p_err);
    EXPECT_LE(r.max_u, 1e-8) << s;
    EXPECT_LE(r.max_p_err, 1e-10) << s;
  }
}

}  // namespace
}  // namespace sl
