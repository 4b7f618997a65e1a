// Arnold–Beltrami–Childress flow in a 3D periodic box: u = (sin z + cos y, sin x + cos z,
// sin y + cos x) e^{−νt} is an exact Navier–Stokes solution (∇×u = u, so (u·∇)u = ∇|u|²/2 and
// p = −ρ|u|²/2), exercising all three momentum components and their cross convection in 3D
// (thesis 3.2.2) with central convection: observed order of velocity and pressure errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "solver/flow/filled_flow.hpp"
#include "solver/flow/open_apertures.hpp"

using namespace sl;

namespace {

Vec3 abc(const Vec3& x) {
  return Vec3(std::sin(x.z()) + std::cos(x.y()), std::sin(x.x()) + std::cos(x.z()), std::sin(x.y()) + std::cos(x.x()));
}

struct Err {
  double vel, p;
};

Err run_abc(int n, double nu, double T) {
  const double L = 2 * std::numbers::pi;
  Grid g(Axis::uniform(n, 0, L, true), Axis::uniform(n, 0, L, true), Axis::uniform(n, 0, L, true));
  Comm comm(g);
  Apertures ap(g);
  fill_open_box_apertures(g, comm, ap);
  FluidProps fl;
  fl.rho = 1.0;
  fl.nu = nu;
  fl.g = Vec3::Zero();
  FlowOptions opt;
  opt.momentum.convection = Convection::Central;
  opt.pressure_solver = "pcg-jacobi";
  opt.pressure.rel_tol = 1e-12;
  FilledFlow flow(g, comm, ap, FlowBoundary::walls(g), fl, opt);
  FlowState& s = flow.state();
  auto face_point = [&](int d, int i, int j, int k) {
    Vec3 x(g.x().centre(i), g.y().centre(j), g.z().centre(k));
    x[d] = g.axis(d).face((d == 0 ? i : (d == 1 ? j : k)) + 1);
    return x;
  };
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) s.vel(d)(i, j, k) = abc(face_point(d, i, j, k))[d];
  flow.apply_bc();
  const double h = L / n;
  const int steps = static_cast<int>(std::ceil(T / (0.25 * h * h)));
  const double dt = T / steps;
  for (int st = 0; st < steps; ++st) flow.step(dt);
  const double F = std::exp(-nu * T);
  double ev = 0, ep = 0, pm = 0, pem = 0;
  const double N = static_cast<double>(n) * n * n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        pm += s.p(i, j, k) / N;
        pem += -0.5 * abc(Vec3(g.x().centre(i), g.y().centre(j), g.z().centre(k))).squaredNorm() * F * F / N;
      }
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        for (int d = 0; d < 3; ++d) {
          const double e = s.vel(d)(i, j, k) - abc(face_point(d, i, j, k))[d] * F;
          ev = std::isfinite(e) ? std::max(ev, std::abs(e)) : 1e300;
        }
        const double pe = -0.5 * abc(Vec3(g.x().centre(i), g.y().centre(j), g.z().centre(k))).squaredNorm() * F * F;
        const double dp = std::abs((s.p(i, j, k) - pm) - (pe - pem));
        ep = std::isfinite(dp) ? std::max(ep, dp) : 1e300;
      }
  std::printf("ABC n=%d steps=%d: max velocity error %.3e, max pressure error %.3e\n", n, steps, ev, ep);
  return {ev, ep};
}

}  // namespace

// Central convection and diffusion: second order in space; δt = h²/4 makes the Euler time
// error O(h²). Asserted: L∞ order ≥ 1.8 between 16³ and 32³ for velocity and pressure
// (8³ → 16³ printed; 8 cells per period is pre-asymptotic).
TEST(FlowBeltrami, Central3DSecondOrder) {
  const Err a = run_abc(8, 0.1, 0.5), b = run_abc(16, 0.1, 0.5), c = run_abc(32, 0.1, 0.5);
  std::printf("ABC orders: velocity %.3f, %.3f; pressure %.3f, %.3f\n", std::log2(a.vel / b.vel), std::log2(b.vel / c.vel),
              std::log2(a.p / b.p), std::log2(b.p / c.p));
  EXPECT_GE(std::log2(b.vel / c.vel), 1.8);
  EXPECT_GE(std::log2(b.p / c.p), 1.8);
}
