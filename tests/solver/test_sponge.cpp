// Damping zones at the canal's open ends (issue #11 item 5; solver/flow/sponge.hpp): the profile
// σ = rate·s², the implicit damping of the old velocity (faces outside the zones untouched
// bitwise), still water staying still, and the reflection coefficient of a zone in a 2D
// numerical wave tank (a linear wave packet against a zone of one or two wavelengths).
#include "solver/flow/open_apertures.hpp"
#include "solver/flow/sponge.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace sl {
namespace {

Vec3 face_position(const Grid& g, int q, int i, int j, int k) {
  const int id[3] = {i, j, k};
  Vec3 x;
  for (int d = 0; d < 3; ++d) x[d] = d == q ? g.axis(d).face(id[d] + 1) : g.axis(d).centre(id[d]);
  return x;
}

void fill_random(FlowState& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int q = 0; q < 3; ++q) {
    Field& f = s.vel(q);
    for (std::size_t n = 0; n < f.size(); ++n) f[n] = U(rng);
  }
}

// σ(x) = rate·s²: 0 at and inside a zone's inner edge, rate at the domain end, rate/4 half-way;
// the larger of overlapping zones; a zone on a periodic axis is ignored.
TEST(Sponge, SigmaProfile) {
  const Grid g(Axis::uniform(4, 0.0, 1.0, true), Axis::uniform(20, 0.0, 10.0), Axis::uniform(8, -1.0, 1.0));
  SpongeZones z;
  EXPECT_FALSE(z.active());
  z.length[1] = {2.0, 4.0};
  EXPECT_FALSE(z.active());  // rate 0
  z.rate = 3.0;
  EXPECT_TRUE(z.active());
  auto sig = [&](double y, double zz = 0.0, double x = 0.5) { return sponge_sigma(g, z, Vec3(x, y, zz)); };
  EXPECT_EQ(sig(10.0), 3.0);
  EXPECT_EQ(sig(8.0), 3.0 * 0.25);
  EXPECT_EQ(sig(9.0), 3.0 * 0.75 * 0.75);
  EXPECT_EQ(sig(6.0), 0.0);
  EXPECT_EQ(sig(5.0), 0.0);
  EXPECT_EQ(sig(6.0 + 1e-9) > 0.0, true);
  EXPECT_EQ(sig(0.0), 3.0);
  EXPECT_EQ(sig(1.0), 3.0 * 0.25);
  EXPECT_EQ(sig(2.0), 0.0);
  EXPECT_EQ(sig(10.5), 3.0);  // beyond the end (ghosts): the outer-edge rate
  z.length[2] = {0.0, 1.0};   // a zone at the top overlapping the y zones: the larger σ
  EXPECT_EQ(sig(5.0, 0.5), 3.0 * 0.25);
  EXPECT_EQ(sig(9.0, 0.5), 3.0 * 0.75 * 0.75);
  EXPECT_EQ(sig(8.0, 0.75), 3.0 * 0.75 * 0.75);
  z.length[2] = {0.0, 0.0};
  z.length[0] = {0.5, 0.5};  // periodic x: no ends, no zone
  EXPECT_EQ(sig(5.0, 0.0, 0.0), 0.0);
  z.length[1] = {0.0, 0.0};
  EXPECT_FALSE(sponge_sigma(g, z, Vec3(0.0, 5.0, 0.0)) > 0.0);
}

// ũ ← (ũ − uⁿ) + uⁿ/(1 + δt σ) on every stored face, σ from the face's position: bitwise that
// formula inside the zones (so ũ = uⁿ gives exactly uⁿ/(1 + δt σ)), bitwise untouched outside;
// periodic ghost images stay equal to their images; nothing happens when inactive.
TEST(Sponge, DampingExactAndLocal) {
  const Grid g(Axis::uniform(6, 0.0, 1.2), Axis::stretched(30, 0.0, 9.0, 1.02, true), Axis::uniform(10, -1.0, 0.25));
  SpongeZones z;
  z.rate = 2.5;
  z.length[0] = {0.3, 0.0};
  z.length[1] = {1.0, 1.0};  // periodic y: ignored
  z.length[2] = {0.0, 0.4};
  const double dt = 0.07;
  FlowState un(g), star(g);
  fill_random(un, 1);
  fill_random(star, 2);
  // periodic images in the random fields, as the predictor leaves them
  Comm comm(g);
  for (int q = 0; q < 3; ++q) {
    comm.exchange_ghosts(un.vel(q));
    comm.exchange_ghosts(star.vel(q));
  }
  FlowState before(g);
  for (int q = 0; q < 3; ++q) before.vel(q).copy_values(star.vel(q));
  apply_sponge(g, z, dt, un, star);
  const int ng = Grid::ng;
  std::size_t damped = 0, kept = 0;
  for (int q = 0; q < 3; ++q)
    for (int k = -ng; k < g.nz() + ng; ++k)
      for (int j = -ng; j < g.ny() + ng; ++j)
        for (int i = -ng; i < g.nx() + ng; ++i) {
          const double sigma = sponge_sigma(g, z, face_position(g, q, i, j, k));
          const double s0 = before.vel(q)(i, j, k), n0 = un.vel(q)(i, j, k), s1 = star.vel(q)(i, j, k);
          if (sigma > 0.0) {
            EXPECT_EQ(s1, (s0 - n0) + n0 / (1.0 + dt * sigma)) << q << " " << i << " " << j << " " << k;
            ++damped;
          } else {
            EXPECT_EQ(std::memcmp(&s1, &s0, sizeof(double)), 0) << q << " " << i << " " << j << " " << k;
            ++kept;
          }
        }
  EXPECT_GT(damped, 100u);
  EXPECT_GT(kept, 100u);
  // periodic images: the ghost rows of y equal their interior images after the damping
  for (int q = 0; q < 3; ++q) {
    const Field& f = star.vel(q);
    for (int k = -ng; k < g.nz() + ng; ++k)
      for (int i = -ng; i < g.nx() + ng; ++i) {
        EXPECT_EQ(f(i, -1, k), f(i, g.ny() - 1, k));
        EXPECT_EQ(f(i, g.ny(), k), f(i, 0, k));
      }
  }
  // the decay factor: ũ = uⁿ gives uⁿ/(1 + δt σ) exactly
  FlowState same(g);
  for (int q = 0; q < 3; ++q) same.vel(q).copy_values(un.vel(q));
  apply_sponge(g, z, dt, un, same);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const double sigma = sponge_sigma(g, z, face_position(g, 2, i, j, k));
        EXPECT_EQ(same.w(i, j, k), un.w(i, j, k) / (1.0 + dt * sigma));
      }
  // inactive zones (rate 0): nothing changes
  SpongeZones off = z;
  off.rate = 0.0;
  FlowState copy(g);
  for (int q = 0; q < 3; ++q) copy.vel(q).copy_values(before.vel(q));
  apply_sponge(g, off, dt, un, copy);
  for (int q = 0; q < 3; ++q)
    EXPECT_EQ(std::memcmp(copy.vel(q).data(), before.vel(q).data(), copy.vel(q).size() * sizeof(double)), 0);
}

// ---- 2D numerical wave tank -------------------------------------------------------------
// Depth h = 1 m, a packet η₀ = a e^{−(y/λ)²} cos(k y) (k h = 1 unless stated, a = 0.01 h, linear)
// at rest against the left wall y = 0 (so its even image travels right as one packet), a probe
// at y = 4λ, the zone's inner edge at 7λ. The window T = (15 + 2 L/λ) λ/c_g holds the
// incident packet and the echo of the zone's far wall (its last part, from 7λ + L, passes the
// probe by (7 + 2L/λ + 3 + 2.5) λ/c_g; 2.5 λ/c_g of dispersive tail more). Reference: the same
// tank long enough that its far-wall echo, travelling at most at √(gh), cannot reach the probe
// within T. The zone's reflection at
// the probe is η_zone − η_ref (same grid, same steps, linear superposition); R = (∫(η_zone −
// η_ref)² dt / ∫(η_wall − η_ref)² dt)^½ against a plain wall at 7λ: R = 1 for total reflection,
// with the same dispersion and window.

struct TankSpec {
  double kh = 1.0;
  int cells_per_lambda = 16;
  // Still level at 0.7 of a cell: the centres of the surface row stay wet. (With the level
  // below those centres, e.g. 8.3 cells per depth, still water itself grows grid-scale noise at
  // this δt, 1e-12 → 1e-2 m in about 1 s without any zone: a free-surface scheme limit, not the
  // sponge's; stable again below δt ≈ T/300.)
  double cells_per_depth = 8.7;
  double steps_per_period = 40;
};

struct TankRun {
  std::vector<double> eta;  // probe elevation per step (m)
  double vol_err = 0.0;     // max relative change of Σ F_s V
  double max_eta_far = 0.0; // still-water check: max |η| ahead of the packet
};

constexpr double kG = 9.81, kDepth = 1.0;

double wavenumber(const TankSpec& t) { return t.kh / kDepth; }
double wavelength(const TankSpec& t) { return 2.0 * M_PI / wavenumber(t); }
double period(const TankSpec& t) { return 2.0 * M_PI / std::sqrt(kG * wavenumber(t) * std::tanh(t.kh)); }
double group_velocity(const TankSpec& t) {
  const double k = wavenumber(t), c = std::sqrt(kG / k * std::tanh(t.kh));
  return 0.5 * c * (1.0 + 2.0 * t.kh / std::sinh(2.0 * t.kh));
}

// Tank of `length` wavelengths with a zone of `zone` wavelengths at its far end (rate in
// units of √(g/h)); amplitude a (0: still water).
TankRun wave_tank(const TankSpec& t, double length, double zone, double rate, double a, double t_end) {
  const double lam = wavelength(t), k = wavenumber(t);
  const double dy = lam / t.cells_per_lambda, dz = kDepth / t.cells_per_depth;
  const int ny = static_cast<int>(std::lround(length * t.cells_per_lambda));
  const int nz = static_cast<int>(std::ceil(t.cells_per_depth)) + 2;
  Grid g(Axis::uniform(1, 0.0, 1.0), Axis::uniform(ny, 0.0, ny * dy), Axis::uniform(nz, -kDepth, -kDepth + nz * dz));
  Comm comm(g);
  Apertures ap(g);
  fill_open_box_apertures(g, comm, ap);
  FluidProps fluid;
  FreeSurfaceOptions opt;
  opt.sponge.length[1][1] = zone * lam;
  opt.sponge.rate = rate * std::sqrt(kG / kDepth);
  FreeSurfaceFlow flow(g, comm, ap, FlowBoundary::walls(g), fluid, opt);
  std::vector<geo::Aabb> columns;  // one water column per cell column: its mean elevation
  for (int j = 0; j < ny; ++j) {
    double m = 0.0;
    const int q = 32;
    for (int s = 0; s < q; ++s) {
      const double y = g.y().face(j) + (s + 0.5) * dy / q;
      m += a * std::exp(-(y / lam) * (y / lam)) * std::cos(k * y) / q;
    }
    geo::Aabb b;
    b.lo = Vec3(-1.0, g.y().face(j), -2.0 * kDepth);
    b.hi = Vec3(2.0, g.y().face(j + 1), m);
    columns.push_back(b);
  }
  fill_water_boxes(g, ap, columns, {}, flow.vof());
  flow.initialise();
  const double V0 = water_volume(g, comm, flow.vof());
  const double dt = period(t) / t.steps_per_period;
  auto eta = [&](int j) {
    double s = 0.0;
    for (int kk = 0; kk < nz; ++kk) s += flow.vof().Fs(0, j, kk) * g.z().h(kk);
    return s - kDepth;
  };
  const int jp = static_cast<int>(std::lround(4.0 * t.cells_per_lambda));
  TankRun r;
  r.eta.push_back(eta(jp));
  const int steps = static_cast<int>(std::ceil(t_end / dt));
  for (int n = 0; n < steps; ++n) {
    const FreeSurfaceStats st = flow.step(dt);
    r.vol_err = std::max(r.vol_err, std::abs(st.volume - V0) / V0);
    r.eta.push_back(eta(jp));
  }
  for (int j = 0; j < ny; ++j) r.max_eta_far = std::max(r.max_eta_far, std::abs(eta(j)));
  return r;
}

double energy_of_difference(const TankRun& a, const TankRun& b) {
  double e = 0.0;
  for (std::size_t n = 0; n < a.eta.size(); ++n) e += (a.eta[n] - b.eta[n]) * (a.eta[n] - b.eta[n]);
  return e;
}

struct ReflectionStudy {
  std::vector<double> lengths, rates;
  std::vector<double> R;      // per (length, rate), row-major
  double max_vol_err = 0.0;
  double wall_vs_ref = 0.0;   // (∫(η_wall − η_ref)² / ∫η_ref²)^½: the wall reflects everything
};

ReflectionStudy reflection_study(const TankSpec& t, const std::vector<double>& lengths, const std::vector<double>& rates) {
  const double L_max = *std::max_element(lengths.begin(), lengths.end());
  const double lam = wavelength(t), cg = group_velocity(t), c0 = std::sqrt(kG * kDepth);
  const double T = (15.0 + 2.0 * L_max) * lam / cg;
  const double ref_length = std::ceil(0.5 * (c0 * T / lam + 4.0)) + 0.5;  // its echo at 4λ after T
  const double a = 0.01 * kDepth;
  ReflectionStudy s;
  s.lengths = lengths;
  s.rates = rates;
  const TankRun ref = wave_tank(t, ref_length, 0.0, 0.0, a, T);
  const TankRun wall = wave_tank(t, 7.0, 0.0, 0.0, a, T);
  const double e_wall = energy_of_difference(wall, ref);
  double e_ref = 0.0;
  for (double e : ref.eta) e_ref += e * e;
  s.wall_vs_ref = std::sqrt(e_wall / e_ref);
  s.max_vol_err = std::max(ref.vol_err, wall.vol_err);
  for (double L : lengths)
    for (double rate : rates) {
      const TankRun z = wave_tank(t, 7.0 + L, L, rate, a, T);
      s.R.push_back(std::sqrt(energy_of_difference(z, ref) / e_wall));
      s.max_vol_err = std::max(s.max_vol_err, z.vol_err);
      std::printf("  kh %.2f, %d cells/λ, %.1f cells/h: zone %.1f λ, rate %5.2f √(g/h): R = %.4f (volume %.1e)\n", t.kh,
                  t.cells_per_lambda, t.cells_per_depth, L, rate, s.R.back(), z.vol_err);
    }
  return s;
}

}  // namespace

// Still water in a tank with a zone at each end stays still: the damping acts on the old
// velocity, not on the gravity increment the projection balances (damping ũ as a whole would
// leave a weakened gravity in the zone and spurious waves). 200 steps.
TEST(Sponge, StillWaterStaysStill) {
  const TankSpec t;
  const TankRun r = wave_tank(t, 6.0, 1.5, 2.0, 0.0, 200 * period(t) / t.steps_per_period);
  std::printf("still water with zones: max |η| %.2e m, volume %.1e\n", r.max_eta_far, r.vol_err);
  EXPECT_LT(r.max_eta_far, 1e-10);
  EXPECT_LT(r.vol_err, 1e-12);
}

// Coarse tank (16 cells per wavelength, 8.7 per depth, 40 steps per period; 1.2–2.7 k cells,
// 880 steps a run): a zone of one wavelength at the recommended rate 1.5 √(g/h) and at the
// config's 2 √(g/h). Measured on this grid: R = 0.030 and 0.034 (the rate scan, 16 cells/λ:
// 0.22 at 0.5 √(g/h), too weak, the wave reaches the wall behind the zone; 0.06 at 1; 0.05 at
// 3; 0.09 at 6 and 0.14 at 12, too strong, the ramp itself reflects). Asserted R < 0.06, and
// the water volume conserved to 1e-12 at every step.
TEST(Sponge, WaveTankReflectionHeavy) {
  const auto t0 = std::chrono::steady_clock::now();
  const ReflectionStudy s = reflection_study(TankSpec{}, {1.0}, {1.5, 2.0});
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("wave tank: wall reflection vs reference %.3f, %.1f s\n", s.wall_vs_ref, secs);
  EXPECT_GT(s.wall_vs_ref, 0.8);  // the method sees a total reflection
  for (double R : s.R) EXPECT_LT(R, 0.06);
  EXPECT_LT(s.max_vol_err, 1e-12);
}

// Twice finer (32 cells/λ, 16.7 per depth): R is a property of the zone, not of the grid
// (16 cells/λ gave the same to ±0.001). Measured: one wavelength R = 0.031 (1.5 √(g/h)) and
// 0.033 (2 √(g/h)); two wavelengths 0.0034 and 0.0043. Asserted < 0.06 and < 0.01. About 100 s.
TEST(Sponge, WaveTankReflectionFineSlow) {
  TankSpec t;
  t.cells_per_lambda = 32;
  t.cells_per_depth = 16.7;
  const ReflectionStudy s = reflection_study(t, {1.0, 2.0}, {1.5, 2.0});
  EXPECT_GT(s.wall_vs_ref, 0.8);
  EXPECT_LT(s.R[0], 0.06);
  EXPECT_LT(s.R[1], 0.06);
  EXPECT_LT(s.R[2], 0.01);
  EXPECT_LT(s.R[3], 0.01);
  EXPECT_LT(s.max_vol_err, 1e-12);
}

// Other wave lengths (16 cells/λ), zone of one wavelength: the best rate grows like √(g k)
// (k h = 0.5: 1 √(g/h), R = 0.041; k h = 1: 1.5, R = 0.030; k h = 2: 2, R = 0.013), so a
// fixed rate in √(g/h) is a compromise. Measured at 1.5 and 2 √(g/h): k h = 0.5: 0.048, 0.060;
// k h = 2: 0.031, 0.012. Asserted < 0.1 for both. About 50 s.
TEST(Sponge, WaveTankReflectionDepthsSlow) {
  for (double kh : {0.5, 2.0}) {
    TankSpec t;
    t.kh = kh;
    const ReflectionStudy s = reflection_study(t, {1.0}, {1.5, 2.0});
    EXPECT_GT(s.wall_vs_ref, 0.8) << kh;
    for (double R : s.R) EXPECT_LT(R, 0.1) << kh;
    EXPECT_LT(s.max_vol_err, 1e-12) << kh;
  }
}

}  // namespace sl
