// Plane Poiseuille flow driven by a body force along a periodic channel (central diffusion,
// thesis 3.2.2): between domain walls the discrete steady state is the parabola plus the
// known O(h²) offset of the mirrored-ghost wall; between solid slabs inside the domain (cut-cell
// no-slip walls, MomentumOptions::no_slip_cut_walls) aligned with faces it is the same to
// round-off; with the walls cutting cells it converges to the parabola.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "solver/apertures.hpp"
#include "solver/flow/filled_flow.hpp"
#include "solver/flow/open_apertures.hpp"

using namespace sl;

namespace {

constexpr double kG = 1.0, kNu = 0.1;  // body force (m/s²) along y, viscosity (m²/s)

geo::ConvexPiece slab(double zlo, double zhi) {
  geo::ConvexPiece p;
  p.planes = {{Vec3(0, 0, 1), zhi}, {Vec3(0, 0, -1), -zlo}, {Vec3(1, 0, 0), 10}, {Vec3(-1, 0, 0), 10},
              {Vec3(0, 1, 0), 10}, {Vec3(0, -1, 0), 10}};
  p.bounds.lo = Vec3(-10, -10, zlo);
  p.bounds.hi = Vec3(10, 10, zhi);
  return p;
}

// Steady channel velocity v(z_k) on a grid of nz cells over [z0, z1]; solid slabs below `a` and
// above `b` when `slabs` (else the domain walls are the channel walls).
std::vector<double> channel(int nz, double z0, double z1, bool slabs, double a, double b, Grid** grid_out = nullptr) {
  static std::vector<std::unique_ptr<Grid>> keep;  // the caller reads z positions
  keep.push_back(std::make_unique<Grid>(Axis::uniform(1, 0, 1), Axis::uniform(4, 0, 0.25, true), Axis::uniform(nz, z0, z1)));
  Grid& g = *keep.back();
  if (grid_out) *grid_out = &g;
  Comm comm(g);
  Apertures ap(g);
  if (slabs)
    compute_apertures(g, comm, {slab(z0 - 1, a), slab(b, z1 + 1)}, ap);
  else
    fill_open_box_apertures(g, comm, ap);
  FluidProps fl;
  fl.rho = 1.0;
  fl.nu = kNu;
  fl.g = Vec3(0, kG, 0);
  FlowOptions opt;
  opt.momentum.no_slip_cut_walls = true;
  opt.pressure_solver = "cholmod";
  FilledFlow flow(g, comm, ap, FlowBoundary::walls(g), fl, opt);
  flow.apply_bc();
  const double dt = 0.9 * flow.diffusive_dt_limit();  // apertures and cut-wall shear included
  const int steps = static_cast<int>(15.0 / dt);  // slowest mode e^{−π² ν t}: < 1e-6 at t = 15
  for (int n = 0; n < steps; ++n) flow.step(dt);
  std::vector<double> v(static_cast<std::size_t>(nz));
  for (int k = 0; k < nz; ++k) {
    v[static_cast<std::size_t>(k)] = flow.state().v(0, 1, k);
    EXPECT_TRUE(std::isfinite(v[static_cast<std::size_t>(k)]));  // stable at 0.9 of the limit
  }
  return v;
}

double parabola(double z, double a, double b) { return z > a && z < b ? kG / (2 * kNu) * (z - a) * (b - z) : 0.0; }

}  // namespace

// Domain walls: the mirrored ghost (v_g = −v) makes the discrete steady state exactly the
// parabola + G h²/(8ν) (the 3-point Laplacian is exact on the parabola; the ghost condition
// shifts it by a constant). Asserted to 1e-6 of the centre velocity G/(8ν) (time-stepping
// residual e^{−π²νt} ≈ 4e-7). Then solid slabs inside a larger domain, their surfaces on the
// same faces: the cut-wall shear must reproduce the domain-wall result to round-off (1e-12).
TEST(FlowChannel, PoiseuilleWallsAndSlabs) {
  const int n = 16;
  const double h = 1.0 / n, vmax = kG / (8 * kNu);
  Grid* g = nullptr;
  const std::vector<double> va = channel(n, 0.0, 1.0, false, 0, 1, &g);
  double err = 0;
  for (int k = 0; k < n; ++k) {
    const double z = g->z().centre(k);
    err = std::max(err, std::abs(va[static_cast<std::size_t>(k)] - (parabola(z, 0, 1) + kG * h * h / (8 * kNu))));
  }
  std::printf("Poiseuille, domain walls, 16 cells: max |v − (parabola + G h²/8ν)| = %.2e (v_max %.3f)\n", err, vmax);
  EXPECT_LT(err, 1e-6 * vmax);

  const std::vector<double> vb = channel(n + 8, -4 * h, 1.0 + 4 * h, true, 0.0, 1.0);
  double diff = 0;
  for (int k = 0; k < n; ++k) diff = std::max(diff, std::abs(vb[static_cast<std::size_t>(k + 4)] - va[static_cast<std::size_t>(k)]));
  std::printf("Poiseuille, face-aligned solid slabs vs domain walls: max difference %.2e\n", diff);
  EXPECT_LT(diff, 1e-12 * vmax);
}

// Walls cutting cells (at 0.37 h and 0.37 h + 1 from a face): the cut-wall shear acts on the
// closed part of the control-volume faces, i.e. the wall sits on a grid face up to 0.63 h from
// its true position, so the error is O(h): |v'(wall)| · 0.63 h / v_max = 4 · 0.63/16 ≈ 0.16 at
// 16 cells. Asserted: ≤ 0.2 v_max at 16 cells and decreasing by ≥ 1.6× at 32 (order ≥ 0.7).
TEST(FlowChannel, PoiseuilleCutWallsConverge) {
  double e[2];
  for (int r = 0; r < 2; ++r) {
    const int n = 16 << r;
    const double h = 1.0 / n, a = 0.37 * h, b = a + 1.0, vmax = kG / (8 * kNu);
    Grid* g = nullptr;
    const std::vector<double> v = channel(n + 8, -4 * h, 1.0 + 4 * h, true, a, b, &g);
    e[r] = 0;
    for (int k = 0; k < n + 8; ++k) {
      const double z = g->z().centre(k);
      if (z > a && z < b) e[r] = std::max(e[r], std::abs(v[static_cast<std::size_t>(k)] - parabola(z, a, b)));
    }
    e[r] /= vmax;
    std::printf("Poiseuille, cut walls, %d cells: max error %.4f v_max\n", n, e[r]);
  }
  EXPECT_LE(e[0], 0.2);
  EXPECT_GE(e[0] / e[1], 1.6);
}
