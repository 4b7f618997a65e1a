// Free-slip solids (thesis (2.49), ∂u_t/∂n = 0 at the canal and the hull;
// MomentumOptions::free_slip_solids): a uniform flow along a wall that cuts the cells
// obliquely is an exact steady Stokes solution with a stress-free wall, so it must keep its
// velocity to round-off; with the default treatment (closed faces couple with their stored 0)
// and with cut-wall no-slip the wall shear slows it down.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "solver/apertures.hpp"
#include "solver/flow/filled_flow.hpp"

using namespace sl;

namespace {

// The solid band a <= z − y <= b of the unit square, periodic in y and z (its images shifted by
// ±1 in z − y): a channel at 45° whose walls cut the cells obliquely.
std::vector<geo::ConvexPiece> diagonal_band(double a, double b) {
  std::vector<geo::ConvexPiece> pieces;
  for (int m = -1; m <= 1; ++m) {
    geo::ConvexPiece p;
    p.planes = {{Vec3(0, -1, 1), b + m}, {Vec3(0, 1, -1), -(a + m)}, {Vec3(1, 0, 0), 2},  {Vec3(-1, 0, 0), 1},
                {Vec3(0, 1, 0), 1.5},    {Vec3(0, -1, 0), 0.5},      {Vec3(0, 0, 1), 1.5}, {Vec3(0, 0, -1), 0.5}};
    p.bounds.lo = Vec3(-1, -0.5, -0.5);
    p.bounds.hi = Vec3(2, 1.5, 1.5);
    pieces.push_back(p);
  }
  return pieces;
}

struct PlugResult {
  double max_dev = 0.0;   // max |q − U| over open faces, relative to U
  double mean_loss = 0.0; // 1 − mean q / U over open faces
  int cut_faces = 0;      // open faces with 0 < A < 1
  double dt_limit = 0.0;
};

// Plug flow (v, w) = U (1, 1) along the band (Stokes, no gravity) for `steps` steps of 0.9 × the
// diffusive limit of the chosen treatment.
PlugResult plug_flow(int n, bool free_slip, bool no_slip_cut, int steps) {
  Grid g(Axis::uniform(1, 0, 1), Axis::uniform(n, 0, 1, true), Axis::uniform(n, 0, 1, true));
  Comm comm(g);
  Apertures ap(g);
  compute_apertures(g, comm, diagonal_band(0.23, 0.51), ap);
  FluidProps fl;
  fl.rho = 1.0;
  fl.nu = 0.1;
  fl.g = Vec3::Zero();
  FlowOptions opt;
  opt.momentum.convect = false;
  opt.momentum.gravity = false;
  opt.momentum.free_slip_solids = free_slip;
  opt.momentum.no_slip_cut_walls = no_slip_cut;
  opt.pressure_solver = "cholmod";
  opt.pressure.rel_tol = 1e-14;
  FilledFlow flow(g, comm, ap, FlowBoundary::walls(g), fl, opt);
  const double U = 1.0;
  const Field* A[3] = {&ap.Ax, &ap.Ay, &ap.Az};
  PlugResult r;
  for (int d = 1; d < 3; ++d) {
    Field& q = flow.state().vel(d);
    for (std::size_t f = 0; f < q.size(); ++f) q[f] = (*A[d])[f] > 0.0 ? U : 0.0;  // closed faces hold 0
  }
  flow.apply_bc();
  r.dt_limit = flow.diffusive_dt_limit();
  for (int s = 0; s < steps; ++s) flow.step(0.9 * r.dt_limit);
  double sum = 0.0;
  int cnt = 0;
  for (int d = 1; d < 3; ++d)
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j) {
        const double a = (*A[d])(0, j, k);
        if (!(a > 0.0)) continue;
        const double q = flow.state().vel(d)(0, j, k);
        EXPECT_TRUE(std::isfinite(q));
        r.max_dev = std::max(r.max_dev, std::abs(q - U) / U);
        sum += q;
        ++cnt;
        if (a < 1.0) ++r.cut_faces;
      }
  r.mean_loss = 1.0 - sum / (cnt * U);
  return r;
}

}  // namespace

// 45° walls through 16 × 16 cells (every wall cell cut; faces across the wall closed while the
// control-volume faces next to them are partly open). 200 steps of 0.9 δt_diff ≈ 1.75 s, about
// 0.7 W²/ν for the channel width W = 0.28/√2 … 0.72/√2 ≈ 0.51 m: free-slip keeps the plug to
// round-off (asserted 1e-12 U; measured 4e-16); the default treatment (the open part of a
// control-volume face couples to the 0 stored on the closed face across it) and cut-wall
// no-slip slow it down by far more than 1 % (measured 96 % and 99 %).
TEST(FlowFreeSlip, PlugFlowAlongObliqueCutWalls) {
  const int n = 16, steps = 200;
  const PlugResult fs = plug_flow(n, true, false, steps);
  const PlugResult fs_ns = plug_flow(n, true, true, steps);  // free_slip_solids overrides no_slip_cut_walls
  const PlugResult def = plug_flow(n, false, false, steps);
  const PlugResult ns = plug_flow(n, false, true, steps);
  std::printf("plug along 45° cut walls, %d² cells, %d cut faces, %d steps:\n", n, fs.cut_faces, steps);
  std::printf("  free-slip solids:          max |q − U| %.2e U, mean loss %.2e (δt_diff %.3e s)\n", fs.max_dev, fs.mean_loss,
              fs.dt_limit);
  std::printf("  default (closed faces 0):  max |q − U| %.2e U, mean loss %.2e (δt_diff %.3e s)\n", def.max_dev, def.mean_loss,
              def.dt_limit);
  std::printf("  cut-wall no-slip:          max |q − U| %.2e U, mean loss %.2e (δt_diff %.3e s)\n", ns.max_dev, ns.mean_loss,
              ns.dt_limit);
  EXPECT_GT(fs.cut_faces, 2 * n);
  EXPECT_LT(fs.max_dev, 1e-12);
  EXPECT_EQ(fs_ns.max_dev, fs.max_dev);
  EXPECT_GT(def.mean_loss, 1e-2);
  EXPECT_GT(ns.mean_loss, def.mean_loss);  // the closed parts add shear
  // dropping the couplings to closed faces can only lower the diffusion rate
  EXPECT_GE(fs.dt_limit, def.dt_limit);
  EXPECT_GE(def.dt_limit, ns.dt_limit);
}
