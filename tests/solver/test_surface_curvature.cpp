// Height-function curvature (curvature.hpp) against circles and spheres with exact volume
// fractions, and the surface-tension pressure jump of a resting 2D drop (Laplace: σ/R).
#include "solver/flow/open_apertures.hpp"
#include "solver/surface/curvature.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace sl {
namespace {

// ∫_a^b f by composite 8-point Gauss–Legendre on m panels.
template <class F>
double gauss(F&& f, double a, double b, int m) {
  static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static const double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  double s = 0.0;
  const double h = (b - a) / m;
  for (int p = 0; p < m; ++p) {
    const double c = a + (p + 0.5) * h, r = 0.5 * h;
    for (int q = 0; q < 4; ++q) s += w[q] * r * (f(c - r * x[q]) + f(c + r * x[q]));
  }
  return s;
}

// Area of the disc (centre (yc, zc), radius R) inside [y0, y1] × [z0, z1].
double disc_area(double yc, double zc, double R, double y0, double y1, double z0, double z1) {
  const double a = std::max(y0, yc - R), b = std::min(y1, yc + R);
  if (!(b > a)) return 0.0;
  auto chord = [&](double y) {
    const double s = std::sqrt(std::max(0.0, R * R - (y - yc) * (y - yc)));
    return std::max(0.0, std::min(z1, zc + s) - std::max(z0, zc - s));
  };
  return gauss(chord, a, b, 64);
}

// Volume of the ball (centre c, radius R) inside a cell box.
double ball_volume(const Vec3& c, double R, const Vec3& lo, const Vec3& hi) {
  const double a = std::max(lo.x(), c.x() - R), b = std::min(hi.x(), c.x() + R);
  if (!(b > a)) return 0.0;
  return gauss(
      [&](double x) {
        const double r = std::sqrt(std::max(0.0, R * R - (x - c.x()) * (x - c.x())));
        return disc_area(c.y(), c.z(), r, lo.y(), hi.y(), lo.z(), hi.z());
      },
      a, b, 16);
}

struct KappaError {
  double max_rel = 0.0, mean_rel = 0.0;
  CurvatureStats stats;
};

// 2D disc of radius R in the unit square, n cells a side; κ error over the interface cells.
KappaError disc_error(int n, double R) {
  Grid g(Axis::uniform(1, 0, 1.0 / n), Axis::uniform(n, 0, 1), Axis::uniform(n, 0, 1));
  Comm comm(g);
  Apertures ap(g);
  compute_apertures(g, comm, {}, ap);
  Vof vof(g);
  const double yc = 0.5 + 0.013, zc = 0.5 - 0.021;  // off the grid's symmetry
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      const double A = disc_area(yc, zc, R, g.y().face(j), g.y().face(j + 1), g.z().face(k), g.z().face(k + 1));
      vof.Fs(0, j, k) = A / (g.y().h(j) * g.z().h(k));
    }
  equivalent_fraction(g, ap, vof);
  reconstruct(g, ap, vof);
  Field kappa(g, Where::Cell, "kappa"), scratch(g, Where::Cell, "s");
  KappaError e;
  e.stats = interface_curvature(g, ap, vof, kappa, scratch);
  int m = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      const double c = vof.c(0, j, k);
      if (!(c > 1e-12 && c < 1 - 1e-12)) continue;
      const double err = std::abs(kappa(0, j, k) * R - 1.0);
      e.max_rel = std::max(e.max_rel, err);
      e.mean_rel += err;
      ++m;
    }
  e.mean_rel /= m;
  return e;
}

TEST(SurfaceCurvature, DiscConvergesSecondOrder) {
  const double R = 0.25;
  double prev = 0.0;
  for (int n : {32, 64, 128}) {
    const KappaError e = disc_error(n, R);
    std::printf("disc R/h = %5.1f: max |kR - 1| = %.3e, mean %.3e (hf %d, averaged %d, none %d)\n", R * n, e.max_rel,
                e.mean_rel, e.stats.height_function, e.stats.averaged, e.stats.none);
    EXPECT_EQ(e.stats.none, 0);
    if (prev > 0.0) {
      EXPECT_GT(prev / e.mean_rel, 3.5) << "mean curvature error not converging at second order, n = " << n;
    }
    prev = e.mean_rel;
    EXPECT_LT(e.max_rel, 0.1 / (R * n));  // max error below 10 % of h/R
  }
  EXPECT_LT(prev, 1e-3);  // R/h = 32
}

TEST(SurfaceCurvature, SphereMeanCurvature) {
  const int n = 24;
  const double R = 0.3;
  Grid g(Axis::uniform(n, 0, 1), Axis::uniform(n, 0, 1), Axis::uniform(n, 0, 1));
  Comm comm(g);
  Apertures ap(g);
  compute_apertures(g, comm, {}, ap);
  Vof vof(g);
  const Vec3 c(0.5 + 0.011, 0.5 - 0.017, 0.5 + 0.007);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 lo(g.x().face(i), g.y().face(j), g.z().face(k)), hi(g.x().face(i + 1), g.y().face(j + 1), g.z().face(k + 1));
        vof.Fs(i, j, k) = ball_volume(c, R, lo, hi) / g.cell_volume(i, j, k);
      }
  equivalent_fraction(g, ap, vof);
  reconstruct(g, ap, vof);
  Field kappa(g, Where::Cell, "kappa"), scratch(g, Where::Cell, "s");
  const CurvatureStats st = interface_curvature(g, ap, vof, kappa, scratch);
  double sum = 0.0, worst = 0.0;
  int m = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double cc = vof.c(i, j, k);
        if (!(cc > 1e-12 && cc < 1 - 1e-12)) continue;
        sum += kappa(i, j, k);
        worst = std::max(worst, std::abs(kappa(i, j, k) * R / 2.0 - 1.0));
        ++m;
      }
  const double mean = sum / m;
  std::printf("sphere R/h = %.1f: mean kR/2 = %.5f, max |kR/2 - 1| = %.3e (hf %d, averaged %d, none %d)\n", R * n,
              mean * R / 2.0, worst, st.height_function, st.averaged, st.none);
  EXPECT_NEAR(mean * R / 2.0, 1.0, 0.01);
  EXPECT_LT(worst, 0.15);
  EXPECT_EQ(st.none, 0);
}

// A resting 2D drop without gravity: the water pressure settles at p0 + σ/R (Laplace), the
// parasitic currents stay small, and σ = 0 leaves p = p0.
TEST(SurfaceTension, LaplacePressureOfA2dDrop) {
  const int n = 48;
  const double L = 0.02, R = 0.005, sigma = 0.0728;
  Grid g(Axis::uniform(1, 0, L / n), Axis::uniform(n, 0, L), Axis::uniform(n, 0, L));
  Comm comm(g);
  Apertures ap(g);
  compute_apertures(g, comm, {}, ap);
  FluidProps fluid;
  fluid.g = Vec3::Zero();
  fluid.rho = 1000.0;
  fluid.nu = 1e-6;
  FreeSurfaceOptions opt;
  opt.sigma = sigma;
  opt.pressure.rel_tol = 1e-10;
  FreeSurfaceFlow flow(g, comm, ap, FlowBoundary::walls(g), fluid, opt);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      const double A = disc_area(0.5 * L, 0.5 * L, R, g.y().face(j), g.y().face(j + 1), g.z().face(k), g.z().face(k + 1));
      flow.vof().Fs(0, j, k) = A / (g.y().h(j) * g.z().h(k));
    }
  flow.initialise();
  double t = 0.0;
  int steps = 0;
  while (t < 0.02) {
    const double dt = std::min(flow.cfl_dt(0.25), 2e-4);
    flow.step(dt);
    t += dt;
    ++steps;
  }
  // mean pressure of the cells well inside the drop
  double s = 0.0;
  int m = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      const double dy = g.y().centre(j) - 0.5 * L, dz = g.z().centre(k) - 0.5 * L;
      if (std::sqrt(dy * dy + dz * dz) < 0.5 * R) {
        s += flow.state().p(0, j, k);
        ++m;
      }
    }
  const double p_in = s / m, umax = flow.max_wet_velocity();
  std::printf("2D drop R/h = %.0f, %d steps to t = %.3f s: p_in = %.4f Pa vs sigma/R = %.4f Pa (%.2e rel), max |u| = %.2e m/s\n",
              R * n / L, steps, t, p_in, sigma / R, p_in / (sigma / R) - 1.0, umax);
  EXPECT_NEAR(p_in / (sigma / R), 1.0, 0.02);
  EXPECT_LT(umax, 5e-3);  // parasitic currents (capillary velocity σ/(ρν) = 73 m/s)
}

}  // namespace
}  // namespace sl
