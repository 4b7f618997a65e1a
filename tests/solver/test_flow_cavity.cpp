// Lid-driven cavity (2D in the y-z plane, lid z = 1 moving in +y at U = 1): steady centreline
// velocities of the flow core (central convection, forward Euler to a steady state) against
// Ghia, Ghia & Shin (1982), J. Comput. Phys. 48:387–411, Tables I and II.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "solver/flow/filled_flow.hpp"
#include "solver/flow/open_apertures.hpp"

using namespace sl;

namespace {

// Ghia et al. Table I: the lid-parallel velocity along the vertical centreline (here v(y = ½, z)).
const double kGhiaZ[17] = {1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
                           0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547, 0.0000};
const double kGhiaU100[17] = {1.00000,  0.84123,  0.78871,  0.73722,  0.68717,  0.23151,  0.00332,  -0.13641, -0.20581,
                              -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717, 0.00000};
const double kGhiaU1000[17] = {1.00000,  0.65928,  0.57492,  0.51117,  0.46604,  0.33304,  0.18719,  0.05702,  -0.06080,
                               -0.10648, -0.27805, -0.38289, -0.29730, -0.22220, -0.20196, -0.18109, 0.00000};
// Table II: the vertical velocity along the horizontal centreline (here w(y, z = ½)).
const double kGhiaY[17] = {1.0000, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000,
                           0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625, 0.0000};
const double kGhiaV100[17] = {0.00000, -0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533, 0.05454,
                              0.17527, 0.17507,  0.16077,  0.12317,  0.10890,  0.10091,  0.09233,  0.00000};
const double kGhiaV1000[17] = {0.00000, -0.21388, -0.27669, -0.33714, -0.39188, -0.51550, -0.42665, -0.31966, 0.02526,
                               0.32235, 0.33075,  0.37095,  0.32627,  0.30353,  0.29012,  0.27485,  0.00000};

// Linear interpolation of samples (xs ascending) at x.
double interp(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  if (it == xs.begin()) return ys.front();
  if (it == xs.end()) return ys.back();
  const std::size_t i = static_cast<std::size_t>(it - xs.begin());
  const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return (1 - t) * ys[i - 1] + t * ys[i];
}

struct CavityResult {
  double dev_u = 0, dev_v = 0;  // max |computed − Ghia| on the two centrelines (units of U)
  double t = 0;
  int steps = 0;
  double rate = 0;              // final max |∂v/∂t| (U²/L)
  double mean_iterations = 0;
};

CavityResult run_cavity(int n, double Re, double t_max, const std::string& solver, double steady_rate, double stretch = 1.0,
                        Convection conv = Convection::Central) {
  const double U = 1.0, L = 1.0;
  auto axis = [&](void) {
    // symmetric stretching toward both walls: cells grow by `stretch` to the middle
    if (stretch == 1.0) return Axis::uniform(n, 0.0, L);
    const Axis half = Axis::stretched(n / 2, 0.0, 0.5 * L, stretch);
    std::vector<double> f(static_cast<std::size_t>(n) + 1);
    for (int i = 0; i <= n / 2; ++i) {
      f[static_cast<std::size_t>(i)] = half.face(i);
      f[static_cast<std::size_t>(n - i)] = L - half.face(i);
    }
    return Axis::from_faces(f);
  };
  Grid g(Axis::uniform(1, 0.0, 1.0), axis(), axis());
  Comm comm(g);
  Apertures ap(g);
  fill_open_box_apertures(g, comm, ap);
  FlowBoundary bc = FlowBoundary::walls(g);
  bc.at(0, 0).kind = bc.at(0, 1).kind = SideKind::FreeSlip;
  bc.at(2, 1).kind = SideKind::MovingLid;
  bc.at(2, 1).wall_velocity = Vec3(0.0, U, 0.0);
  FluidProps fl;
  fl.rho = 1.0;
  fl.nu = U * L / Re;
  fl.g = Vec3::Zero();
  FlowOptions opt;
  opt.momentum.convection = conv;
  opt.pressure_solver = solver;
  opt.pressure.rel_tol = 1e-10;
  FilledFlow flow(g, comm, ap, bc, fl, opt);
  flow.apply_bc();
  // forward Euler + central: diffusive limit and the cell-Péclet limit δt ≤ 2ν/U² (von Neumann)
  // (upwind: the convective and diffusive rates add, δt ≤ 1/(1/δt_diff + 2U/h))
  const double dt_diff = diffusive_dt_limit(g, fl.nu), h = g.y().min_h();
  const double dt = conv == Convection::Central ? 0.9 * std::min({dt_diff, 2.0 * fl.nu / (U * U), 0.5 * h / U})
                                                : 0.9 / (1.0 / dt_diff + 2.0 * U / h);
  CavityResult r;
  FlowState& s = flow.state();
  Field v_old = s.v;
  long iters = 0;
  const int check = 200;
  while (r.t < t_max) {
    const FlowStats st = flow.step(dt);
    iters += st.pressure.iterations;
    r.t += dt;
    ++r.steps;
    if (r.steps % check == 0) {
      double m = 0;
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j) {
          const double dv = std::abs(s.v(0, j, k) - v_old(0, j, k));
          m = std::isfinite(dv) ? std::max(m, dv) : 1e300;  // a blow-up is never "steady"
        }
      r.rate = m / (check * dt);
      v_old = s.v;
      if (r.rate < steady_rate) break;  // steady: |∂v/∂t| < steady_rate U²/L
    }
  }
  r.mean_iterations = static_cast<double>(iters) / r.steps;
  EXPECT_TRUE(std::isfinite(r.rate) && r.rate < 1e299) << "cavity run blew up";
  // v on the vertical centreline y = ½ (a y-face for even n) at cell centres z_k, walls added
  const int jm = n / 2 - 1;
  std::vector<double> zs{0.0}, vs{0.0};
  for (int k = 0; k < n; ++k) {
    zs.push_back(g.z().centre(k));
    vs.push_back(s.v(0, jm, k));
  }
  zs.push_back(L);
  vs.push_back(U);
  std::vector<double> ys{0.0}, ws{0.0};
  for (int j = 0; j < n; ++j) {
    ys.push_back(g.y().centre(j));
    ws.push_back(s.w(0, j, jm));
  }
  ys.push_back(L);
  ws.push_back(0.0);
  const double* gu = Re < 500 ? kGhiaU100 : kGhiaU1000;
  const double* gv = Re < 500 ? kGhiaV100 : kGhiaV1000;
  for (int m = 0; m < 17; ++m) {
    const double du = std::abs(interp(zs, vs, kGhiaZ[m]) - gu[m]), dw = std::abs(interp(ys, ws, kGhiaY[m]) - gv[m]);
    r.dev_u = std::isfinite(du) ? std::max(r.dev_u, du) : 1e300;
    r.dev_v = std::isfinite(dw) ? std::max(r.dev_v, dw) : 1e300;
  }
  std::printf("cavity Re=%g n=%d stretch=%g: t=%.2f steps=%d dt=%.2e |dv/dt|=%.1e mean p-iterations %.1f (%s)\n"
              "  max |u - Ghia| = %.4f U on x=1/2,  max |v - Ghia| = %.4f U on y=1/2\n",
              Re, n, stretch, r.t, r.steps, dt, r.rate, r.mean_iterations, solver.c_str(), r.dev_u, r.dev_v);
  return r;
}

}  // namespace

// Steady state: |∂v/∂t| < 1e-4 U²/L (the remaining transient decays like e^{−λt} with λ ≈ 0.5 L/U
// at Re = 100, so the profile is within ~2e-4 U of its limit, far below the bounds).
// 64² in CI: measured 0.0037 / 0.0085 U here and 0.0048 / 0.0089 U at 128², i.e. the grid
// converged result differs from Ghia's 129² values by ≈ 0.01 U (Ghia's own accuracy: their
// scheme is formally first order upwind with defect correction); 0.015 U is asserted. At
// Re = 100 the profile is diffusion-dominated: first-order upwind convection still gives
// 0.0109 / 0.0073 U at 64² (measured; the scheme orders are asserted by the Taylor–Green
// tests), while a lid ghost half a cell off or an unconverged state fails the bound.
TEST(FlowCavity, Re100Grid64) {
  const CavityResult r = run_cavity(64, 100.0, 40.0, "cholmod", 1e-4);
  EXPECT_LT(r.rate, 1e-4);
  EXPECT_LE(r.dev_u, 0.015);
  EXPECT_LE(r.dev_v, 0.015);
}

// The brief's bound: max deviation ≤ 0.02 U at 128² for Re = 100 (10 000 steps, ~50 s CPU in Release).
TEST(FlowCavity, HeavyRe100Grid128) {
  const CavityResult r = run_cavity(128, 100.0, 40.0, "cholmod", 1e-4);
  EXPECT_LT(r.rate, 1e-4);
  EXPECT_LE(r.dev_u, 0.02);
  EXPECT_LE(r.dev_v, 0.02);
}

// Re = 1000 at 128²: thin wall layers; measured 0.0032 / 0.0118 U (t = 47, 26 200 steps,
// ~2 min on one core). Bound 0.03 U: below the brief's 0.05, with margin for the slower decay of
// the last transient at Re = 1000 (|∂v/∂t| < 1e-4 with λ ≈ 0.1 leaves ≈ 1e-3 U). Minutes:
// manual runs only (Slow).
TEST(FlowCavity, SlowRe1000Grid128) {
  const CavityResult r = run_cavity(128, 1000.0, 200.0, "cholmod", 1e-4);
  EXPECT_LT(r.rate, 1e-4);
  EXPECT_LE(r.dev_u, 0.03);
  EXPECT_LE(r.dev_v, 0.03);
}

// Re = 100 on a stretched grid (cells growing by 1.05 from both walls to the middle, 48
// cells): the stretched-grid fluxes must give the same profile; bound as for the uniform 64².
TEST(FlowCavity, Re100Stretched48) {
  const CavityResult r = run_cavity(48, 100.0, 40.0, "cholmod", 1e-4, 1.05);
  EXPECT_LT(r.rate, 1e-4);
  EXPECT_LE(r.dev_u, 0.015);
  EXPECT_LE(r.dev_v, 0.015);
}
