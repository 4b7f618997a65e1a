// Taylor–Green vortex in 2D (one cell in x, periodic in y and z): the exact decaying solution
// v = sin y cos z F, w = −cos y sin z F, p = ρ/4 (cos 2y + cos 2z) F², F = e^{−2νt}, against the
// flow core with central convection (thesis 3.2.2), on three grids: observed order of the
// velocity and pressure errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <omp.h>

#include "solver/flow/filled_flow.hpp"
#include "solver/flow/open_apertures.hpp"

using namespace sl;

namespace {

struct TgvErrors {
  double vel_l2, vel_linf, p_l2, p_linf;
  int steps;
  int max_iterations;
  double max_div;
};

TgvErrors run_tgv(int n, double nu, double T, double dt_coef, Convection conv) {
  const double L = 2.0 * std::numbers::pi;
  Grid g(Axis::uniform(1, 0.0, 1.0), Axis::uniform(n, 0.0, L, true), Axis::uniform(n, 0.0, L, true));
  Comm comm(g);
  Apertures ap(g);
  fill_open_box_apertures(g, comm, ap);
  FlowBoundary bc = FlowBoundary::walls(g);
  bc.at(0, 0).kind = bc.at(0, 1).kind = SideKind::FreeSlip;  // 2D: no shear across x
  FluidProps fl;
  fl.rho = 1.0;
  fl.nu = nu;
  fl.g = Vec3::Zero();
  FlowOptions opt;
  opt.momentum.convection = conv;
  opt.pressure_solver = "pcg-jacobi";
  opt.pressure.rel_tol = 1e-12;
  FilledFlow flow(g, comm, ap, bc, fl, opt);
  FlowState& s = flow.state();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      const double yc = g.y().centre(j), zc = g.z().centre(k), yf = g.y().face(j + 1), zf = g.z().face(k + 1);
      s.v(0, j, k) = std::sin(yf) * std::cos(zc);
      s.w(0, j, k) = -std::cos(yc) * std::sin(zf);
    }
  flow.apply_bc();
  const double h = L / n;
  const double dt_target = dt_coef * h * h;
  const int steps = static_cast<int>(std::ceil(T / dt_target));
  const double dt = T / steps;
  TgvErrors e{};
  e.steps = steps;
  for (int st = 0; st < steps; ++st) {
    const FlowStats fs = flow.step(dt);
    e.max_iterations = std::max(e.max_iterations, fs.pressure.iterations);
    e.max_div = std::max(e.max_div, fs.max_divergence);
  }
  const double F = std::exp(-2.0 * nu * T);
  double pm = 0.0, pem = 0.0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      pm += s.p(0, j, k);
      pem += 0.25 * (std::cos(2 * g.y().centre(j)) + std::cos(2 * g.z().centre(k))) * F * F;
    }
  pm /= n * n;
  pem /= n * n;
  double sv = 0, sp = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      const double yc = g.y().centre(j), zc = g.z().centre(k), yf = g.y().face(j + 1), zf = g.z().face(k + 1);
      const double ev = s.v(0, j, k) - std::sin(yf) * std::cos(zc) * F;
      const double ew = s.w(0, j, k) + std::cos(yc) * std::sin(zf) * F;
      const double ep = (s.p(0, j, k) - pm) - (0.25 * (std::cos(2 * yc) + std::cos(2 * zc)) * F * F - pem);
      sv += ev * ev + ew * ew;
      sp += ep * ep;
      const bool finite = std::isfinite(ev) && std::isfinite(ew) && std::isfinite(ep);  // NaN never passes
      e.vel_linf = finite ? std::max({e.vel_linf, std::abs(ev), std::abs(ew)}) : 1e300;
      e.p_linf = finite ? std::max(e.p_linf, std::abs(ep)) : 1e300;
    }
  e.vel_l2 = std::sqrt(sv / (2.0 * n * n));
  e.p_l2 = std::sqrt(sp / (n * n));
  return e;
}

}  // namespace

// Central convection and diffusion are second order in space; forward Euler is first order in
// time, so δt = 0.5 h² (diffusive scaling) makes the time error O(h²) too. Asserted: observed
// order ≥ 1.8 (the brief; the scheme's order 2 minus a margin for the pre-asymptotic coarse grid)
// in L2 and L∞ of velocity and pressure between each pair of grids.
TEST(FlowTaylorGreen, CentralSecondOrder) {
  const int ns[3] = {16, 32, 64};
  TgvErrors e[3];
  for (int r = 0; r < 3; ++r) {
    e[r] = run_tgv(ns[r], 0.1, 1.0, 0.5, Convection::Central);
    std::printf("TGV n=%3d steps=%4d  vel L2 %.3e Linf %.3e   p L2 %.3e Linf %.3e   max div %.1e  max it %d\n", ns[r],
                e[r].steps, e[r].vel_l2, e[r].vel_linf, e[r].p_l2, e[r].p_linf, e[r].max_div, e[r].max_iterations);
  }
  for (int r = 0; r < 2; ++r) {
    const double ov2 = std::log2(e[r].vel_l2 / e[r + 1].vel_l2), ovi = std::log2(e[r].vel_linf / e[r + 1].vel_linf);
    const double op2 = std::log2(e[r].p_l2 / e[r + 1].p_l2), opi = std::log2(e[r].p_linf / e[r + 1].p_linf);
    std::printf("TGV order %d->%d: vel L2 %.3f Linf %.3f   p L2 %.3f Linf %.3f\n", ns[r], ns[r + 1], ov2, ovi, op2, opi);
    EXPECT_GE(ov2, 1.8);
    EXPECT_GE(ovi, 1.8);
    EXPECT_GE(op2, 1.8);
    EXPECT_GE(opi, 1.8);
  }
}

// First-order upwind convection: the spatial error is O(h), asserted order in [0.8, 1.3]
// between 32² and 64² (the scheme's order 1 ± the pre-asymptotic spread), so the test would
// catch an upwind scheme that is secretly central or inconsistent.
TEST(FlowTaylorGreen, UpwindFirstOrder) {
  const TgvErrors a = run_tgv(32, 0.1, 1.0, 0.5, Convection::Upwind);
  const TgvErrors b = run_tgv(64, 0.1, 1.0, 0.5, Convection::Upwind);
  const double o = std::log2(a.vel_l2 / b.vel_l2);
  std::printf("TGV upwind: vel L2 %.3e (32) %.3e (64), order %.3f, max iterations %d\n", a.vel_l2, b.vel_l2, o, b.max_iterations);
  EXPECT_GE(o, 0.8);
  EXPECT_LE(o, 1.3);
}

// The blend β·upwind + (1−β)·central: its leading error is β times the upwind scheme's
// first-order error, so at 32² the β = 0.5 error lies between central and upwind and is
// 0.5 ± 0.1 of the upwind error (the central part's O(h²) error is ~0.4 % of upwind's here).
TEST(FlowTaylorGreen, BlendBetweenCentralAndUpwind) {
  const TgvErrors c = run_tgv(32, 0.1, 1.0, 0.5, Convection::Central);
  const TgvErrors u = run_tgv(32, 0.1, 1.0, 0.5, Convection::Upwind);
  const TgvErrors b = run_tgv(32, 0.1, 1.0, 0.5, Convection::Blend);  // default β = 0.5
  std::printf("TGV 32²: vel L2 central %.3e, blend(0.5) %.3e, upwind %.3e, blend/upwind %.3f\n", c.vel_l2, b.vel_l2,
              u.vel_l2, b.vel_l2 / u.vel_l2);
  EXPECT_LT(c.vel_l2, b.vel_l2);
  EXPECT_LT(b.vel_l2, u.vel_l2);
  EXPECT_NEAR(b.vel_l2 / u.vel_l2, 0.5, 0.1);
}

// Every loop writes disjoint faces/cells and every sum goes through the slab-ordered
// Comm::sum_cells, so the result must not depend on the thread count: bitwise equal errors
// after 13 steps with 1 and 2 threads (STYLE.md, reductions that tests compare).
TEST(FlowTaylorGreen, ThreadCountIndependent) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const TgvErrors a = run_tgv(16, 0.1, 1.0, 0.5, Convection::Central);
  omp_set_num_threads(2);
  const TgvErrors b = run_tgv(16, 0.1, 1.0, 0.5, Convection::Central);
  omp_set_num_threads(saved);
  EXPECT_EQ(a.vel_l2, b.vel_l2);
  EXPECT_EQ(a.p_linf, b.p_linf);
}
