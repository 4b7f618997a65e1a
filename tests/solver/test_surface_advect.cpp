// Tests of the conservative geometric VOF advection (Weymouth & Yue 2010 splitting, thesis
// (2.52)): diagonal translation and solid-body rotation of a disc in 2D, a sphere in 3D, and
// Zalesak's slotted disc; volume to round-off, bounds, and the shape error converging.
#include "solver/surface/vof.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

namespace sl {
namespace {

// Fraction of cell (i,j,k) inside `inside` by sub-sampling (sub^d points) — only a way to set up
// an initial field; errors are measured against this same initial field.
void fill_indicator(const Grid& g, Vof& vof, const std::function<bool(double, double, double)>& inside, int sub) {
  const int sx = g.is_2d() ? 1 : sub;
#pragma omp parallel for collapse(2)
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        int in = 0;
        for (int a = 0; a < sx; ++a)
          for (int b = 0; b < sub; ++b)
            for (int c = 0; c < sub; ++c) {
              const double x = g.x().face(i) + (a + 0.5) / sx * g.x().h(i);
              const double y = g.y().face(j) + (b + 0.5) / sub * g.y().h(j);
              const double z = g.z().face(k) + (c + 0.5) / sub * g.z().h(k);
              in += inside(x, y, z) ? 1 : 0;
            }
        vof.Fs(i, j, k) = static_cast<double>(in) / (sx * sub * sub);
      }
}

struct Velocity {
  Field u, v, w;
  explicit Velocity(const Grid& g) : u(g, Where::FaceX, "u"), v(g, Where::FaceY, "v"), w(g, Where::FaceZ, "w") {}
};

// 2D (y,z) velocity from a stream function ψ at cell corners: v = ∂ψ/∂z, w = −∂ψ/∂y as
// differences along each face, so the discrete divergence is zero up to round-off.
void stream_velocity(const Grid& g, Velocity& vel, const std::function<double(double, double)>& psi) {
  for (int k = -1; k < g.nz(); ++k)
    for (int j = -1; j < g.ny(); ++j) {
      const double y = g.y().face(j + 1), z = g.z().face(k + 1);
      // v on the y-face at y, spanning z ∈ [face(k+1)… ] — v(0,j,k) lives at y_f(j+1), cell k
      if (k >= 0) vel.v(0, j, k) = (psi(y, g.z().face(k + 1)) - psi(y, g.z().face(k))) / g.z().h(k);
      if (j >= 0) vel.w(0, j, k) = -(psi(g.y().face(j + 1), z) - psi(g.y().face(j), z)) / g.y().h(j);
    }
}

struct Result {
  double vol_err, min_F, max_excess, shape_L1;
};

// Run nsteps of δt, return conservation, bounds (worst over all steps) and the L1 shape error
// Σ|F − F₀| V / (perimeter-free normalisation: divided by the initial volume).
Result run(const Grid& g, Vof& vof, const Velocity& vel, double dt, int nsteps) {
  Comm comm(g);
  Apertures ap(g);
  Field F0 = vof.Fs;
  const double V0 = water_volume(g, comm, vof);
  Result r{0.0, 1.0, -1.0, 0.0};
  for (int s = 0; s < nsteps; ++s) {
    advect(g, comm, ap, vel.u, vel.v, vel.w, dt, vof);
    r.vol_err = std::max(r.vol_err, std::abs(water_volume(g, comm, vof) - V0) / V0);
    r.min_F = std::min(r.min_F, min_fraction(g, comm, vof));
    r.max_excess = std::max(r.max_excess, max_excess(g, comm, ap, vof));
  }
  r.shape_L1 = comm.sum_cells([&](int i, int j, int k) {
                 return std::abs(vof.Fs(i, j, k) - F0(i, j, k)) * g.cell_volume(i, j, k);
               }) / V0;
  return r;
}

TEST(SurfaceAdvect, DiagonalTranslation2DConservesAndConvergesHeavy) {
  // Disc of radius 0.15 in the periodic unit square, velocity (1, 1) for one period (t = 1),
  // CFL 0.25 per direction. Volume must stay to 1e-12 relative (round-off accumulates over
  // ≤ 1024 steps of ~1e-16 each), bounds [−1e-12, 1 + 1e-12], and the L1 shape error must
  // converge at ≥ first order (PLIC + WY is ~second order for translation; 1.0 leaves margin).
  double err[3];
  const int ns[3] = {32, 64, 128};
  for (int t = 0; t < 3; ++t) {
    const int n = ns[t];
    Grid g(Axis::uniform(1, 0.0, 1.0 / n), Axis::uniform(n, 0.0, 1.0, true), Axis::uniform(n, 0.0, 1.0, true));
    Vof vof(g);
    fill_indicator(g, vof, [](double, double y, double z) { return std::hypot(y - 0.5, z - 0.5) < 0.15; }, 16);
    Velocity vel(g);
    vel.v.fill(1.0);
    vel.w.fill(1.0);
    const int steps = 4 * n;
    const Result r = run(g, vof, vel, 1.0 / steps, steps);
    std::printf("translation 2D n=%d: volume %.3e, min %.3e, excess %.3e, L1 %.4e\n", n, r.vol_err, r.min_F,
                r.max_excess, r.shape_L1);
    EXPECT_LT(r.vol_err, 1e-12);
    EXPECT_GT(r.min_F, -1e-12);
    EXPECT_LT(r.max_excess, 1e-12);
    err[t] = r.shape_L1;
  }
  const double order = std::log2(err[1] / err[2]);
  std::printf("translation 2D order (64→128): %.2f (32→64: %.2f)\n", order, std::log2(err[0] / err[1]));
  EXPECT_GT(order, 1.0);
  EXPECT_LT(err[2], 0.02);
}

TEST(SurfaceAdvect, Rotation2DConservesAndConvergesHeavy) {
  // Disc radius 0.15 centred at (0.5, 0.75) in the walled unit square rotated once about the
  // centre (ψ = −π((y−½)² + (z−½)²), ω = 2π), CFL ≤ 0.5 at the disc's outer edge.
  double err[3];
  const int ns[3] = {32, 64, 128};
  for (int t = 0; t < 3; ++t) {
    const int n = ns[t];
    Grid g(Axis::uniform(1, 0.0, 1.0 / n), Axis::uniform(n, 0.0, 1.0), Axis::uniform(n, 0.0, 1.0));
    Vof vof(g);
    fill_indicator(g, vof, [](double, double y, double z) { return std::hypot(y - 0.5, z - 0.75) < 0.15; }, 16);
    Velocity vel(g);
    const double pi = std::acos(-1.0);
    stream_velocity(g, vel, [&](double y, double z) { return -pi * ((y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5)); });
    const int steps = 8 * n;  // |u| ≤ 2π·0.4 ≈ 2.5 → CFL = 2.5/(8 n)·n ≈ 0.31
    const Result r = run(g, vof, vel, 1.0 / steps, steps);
    std::printf("rotation 2D n=%d: volume %.3e, min %.3e, excess %.3e, L1 %.4e\n", n, r.vol_err, r.min_F,
                r.max_excess, r.shape_L1);
    EXPECT_LT(r.vol_err, 1e-12);
    EXPECT_GT(r.min_F, -1e-12);
    EXPECT_LT(r.max_excess, 1e-12);
    err[t] = r.shape_L1;
  }
  const double order = std::log2(err[1] / err[2]);
  std::printf("rotation 2D order (64→128): %.2f (32→64: %.2f)\n", order, std::log2(err[0] / err[1]));
  EXPECT_GT(order, 1.0);
}

TEST(SurfaceAdvect, ZalesakSlottedDiscHeavy) {
  // Zalesak (1979) on 100 × 100 cells: slotted disc radius 0.15 at (0.5, 0.75), slot width 0.05,
  // depth 0.25, one revolution. Measured here: Σ|F − F₀|V / V₀ = 2.58e-2 (the slot corners are
  // rounded by about one cell, as PLIC schemes do at 100²); the bound 3e-2 is that value plus a
  // 15% margin, a regression guard on the reconstruction, with exact conservation and bounds.
  const int n = 100;
  Grid g(Axis::uniform(1, 0.0, 1.0 / n), Axis::uniform(n, 0.0, 1.0), Axis::uniform(n, 0.0, 1.0));
  Vof vof(g);
  fill_indicator(g, vof,
                 [](double, double y, double z) {
                   const bool disc = std::hypot(y - 0.5, z - 0.75) < 0.15;
                   const bool slot = std::abs(y - 0.5) < 0.025 && z < 0.85;
                   return disc && !slot;
                 },
                 16);
  Velocity vel(g);
  const double pi = std::acos(-1.0);
  stream_velocity(g, vel, [&](double y, double z) { return -pi * ((y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5)); });
  const int steps = 8 * n;
  const Result r = run(g, vof, vel, 1.0 / steps, steps);
  std::printf("zalesak 100^2: volume %.3e, min %.3e, excess %.3e, L1 %.4e\n", r.vol_err, r.min_F, r.max_excess,
              r.shape_L1);
  EXPECT_LT(r.vol_err, 1e-12);
  EXPECT_GT(r.min_F, -1e-12);
  EXPECT_LT(r.max_excess, 1e-12);
  EXPECT_LT(r.shape_L1, 3e-2);
}

TEST(SurfaceAdvect, SphereDiagonalTranslation3DHeavy) {
  // Sphere radius 0.2 in the periodic unit cube, velocity (1, 1, 1) for one period, 32³ and 48³:
  // conservation to 1e-12, bounds, and a decreasing shape error (ratio > 1.5 for a 1.5× finer
  // grid, i.e. order > 1).
  double err[2];
  const int ns[2] = {32, 48};
  for (int t = 0; t < 2; ++t) {
    const int n = ns[t];
    Grid g(Axis::uniform(n, 0.0, 1.0, true), Axis::uniform(n, 0.0, 1.0, true), Axis::uniform(n, 0.0, 1.0, true));
    Vof vof(g);
    fill_indicator(g, vof, [](double x, double y, double z) { return std::hypot(x - 0.5, y - 0.5, z - 0.5) < 0.2; }, 8);
    Velocity vel(g);
    vel.u.fill(1.0);
    vel.v.fill(1.0);
    vel.w.fill(1.0);
    const int steps = 3 * n;
    const Result r = run(g, vof, vel, 1.0 / steps, steps);
    std::printf("translation 3D n=%d: volume %.3e, min %.3e, excess %.3e, L1 %.4e\n", n, r.vol_err, r.min_F,
                r.max_excess, r.shape_L1);
    EXPECT_LT(r.vol_err, 1e-12);
    EXPECT_GT(r.min_F, -1e-12);
    EXPECT_LT(r.max_excess, 1e-12);
    err[t] = r.shape_L1;
  }
  std::printf("translation 3D error ratio 32→48: %.2f (order %.2f)\n", err[0] / err[1], std::log(err[0] / err[1]) / std::log(1.5));
  EXPECT_GT(err[0] / err[1], 1.5);
}

TEST(SurfaceAdvect, QuickRotationConservesAndStaysBounded) {
  // The sanitizer-sized check: half a revolution of the disc at 32², volume to 1e-13 relative
  // (64 steps of round-off), bounds [−1e-12, 1 + 1e-12], and the disc actually moved (its
  // centroid rotated by π about the centre: from z = 0.75 to z ≈ 0.25 within a cell).
  const int n = 32;
  Grid g(Axis::uniform(1, 0.0, 1.0 / n), Axis::uniform(n, 0.0, 1.0), Axis::uniform(n, 0.0, 1.0));
  Vof vof(g);
  fill_indicator(g, vof, [](double, double y, double z) { return std::hypot(y - 0.5, z - 0.75) < 0.15; }, 8);
  Velocity vel(g);
  const double pi = std::acos(-1.0);
  stream_velocity(g, vel, [&](double y, double z) { return -pi * ((y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5)); });
  const Result r = run(g, vof, vel, 0.5 / 128, 128);
  Comm comm(g);
  const double V = water_volume(g, comm, vof);
  const double zc = comm.sum_cells([&](int i, int j, int k) { return vof.Fs(i, j, k) * g.cell_volume(i, j, k) * g.z().centre(k); }) / V;
  std::printf("quick rotation 32^2: volume %.3e, min %.3e, excess %.3e, centroid z %.4f\n", r.vol_err, r.min_F, r.max_excess, zc);
  EXPECT_LT(r.vol_err, 1e-13);
  EXPECT_GT(r.min_F, -1e-12);
  EXPECT_LT(r.max_excess, 1e-12);
  EXPECT_NEAR(zc, 0.25, 1.0 / n);
}

}  // namespace
}  // namespace sl
