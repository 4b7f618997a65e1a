// Hydrostatic provider (buoyancy of the exactly clipped submerged hull): the Appendix A case 2a box
// floats at the Archimedes draft and rolls with the period 2π sqrt(I_x / (ρ g ∇ GM)).
#include "geometry/box_hull.hpp"
#include "motion/hydrostatic.hpp"
#include "motion/phase3_free.hpp"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace sl;
using namespace sl::motion;

namespace {
const double kRho = 999.63, kG = 9.81, kM = 47.8, kL = 1.76, kB = 0.47, kKG = 0.162, kIx = 0.170;

// z_G of the upright box in equilibrium (bisection on the provider's vertical force).
double equilibrium_zG(const HydrostaticWrench& h) {
  double lo = -0.2, hi = 0.2;
  for (int i = 0; i < 200; ++i) {
    RigidState s;
    s.x.z() = 0.5 * (lo + hi);
    (h(s).force.z() > kM * kG ? lo : hi) = s.x.z();
  }
  return 0.5 * (lo + hi);
}
}  // namespace

// Must show 4a: draft = m / (ρ l b) = 0.05778 m (thesis 4.1: "≈ 0.058 m"); the provider's
// equilibrium (G at KG − T above the keel… i.e. keel at z_G − KG) reproduces it to 1e-9 m, and
// the buoyancy's moment vanishes upright (1e-12 N·m).
TEST(Hydrostatic, Case2aBoxFloatsAtArchimedesDraft) {
  geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.rho = kRho;
  hp.gravity = kG;
  hp.z_water = 0.0;
  HydrostaticWrench h(hull, hp);
  const double zG = equilibrium_zG(h);
  const double draft = kKG - zG;  // keel depth below the water
  const double T = kM / (kRho * kL * kB);
  RigidState s;
  s.x.z() = zG;
  std::printf("[hydrostatic] draft=%.6f m (Archimedes %.6f, thesis 0.058) torque=%.2e\n", draft, T,
              h(s).torque.norm());
  EXPECT_NEAR(draft, T, 1e-9);
  EXPECT_NEAR(draft, 0.058, 5e-4);
  EXPECT_LT(h(s).torque.norm(), 1e-12);
}

// Must show 4b: small roll (φ0 = 0.01 rad) from equilibrium, no damping, free 6-DOF motion under
// gravity and buoyancy: the period from the zero crossings of φ equals 2π sqrt(I_x/(ρ g ∇ GM)),
// GM = KB + BM − KG = T/2 + b²/(12 T) − KG, within 1 % (the wall-sided box's restoring moment is
// linear to O(φ²); heave coupling is second order).
TEST(Hydrostatic, Case2aBoxRollPeriod) {
  geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.rho = kRho;
  hp.gravity = kG;
  HydrostaticWrench h(hull, hp);
  const BodyProperties b = BodyProperties::from_gyration(kM, kIx, 0.25 * kL, 0.25 * kL);
  const double T = kM / (kRho * kL * kB), vol = kM / kRho;
  const double GM = 0.5 * T + kB * kB / (12.0 * T) - kKG;
  const double period = 2.0 * M_PI * std::sqrt(b.inertia_body(0, 0) / (kRho * kG * vol * GM));
  RigidState s;
  s.x.z() = equilibrium_zG(h);
  s.q = Quat(Eigen::AngleAxisd(0.01, Vec3::UnitX()));
  const OdeRhs f = [&](double, const OdeVec& y) {
    const RigidState c = unpack_state(y);
    return state_derivative(c, free_acceleration(b, c, h(c), Vec3(0, 0, -kG)));
  };
  OdeVec y = pack_state(s);
  AdaptiveOptions o;
  o.tol_abs = o.tol_rel = 1e-10;
  o.weights = default_state_weights();
  double t = 0.0, dt = 1e-3, prev = 0.01, t0 = -1, t1 = -1;
  int crossings = 0;
  while (crossings < 9 && t < 20.0) {
    const double tp = t;
    const AdaptiveReport r = adaptive_step(f, t, y, std::min(dt, 5e-3), o,
                                           [](OdeVec& v) { normalise_quaternion(v); });
    dt = r.dt_next;
    const double phi = -thesis_heel(unpack_state(y).q);
    if ((phi > 0) != (prev > 0)) {
      const double tc = tp + (t - tp) * prev / (prev - phi);
      ++crossings;
      if (crossings == 1) t0 = tc;
      t1 = tc;
    }
    prev = phi;
  }
  const double measured = 2.0 * (t1 - t0) / (crossings - 1);
  std::printf("[hydrostatic] GM=%.5f m  roll period measured %.5f s, formula %.5f s (rel %.2e)\n",
              GM, measured, period, measured / period - 1.0);
  EXPECT_NEAR(measured / period, 1.0, 0.01);
}

// The righting moment of the provider at finite heel equals the wall-sided formula (exact for a
// box while the waterline stays on the two sides, tan φ < 2T/b = 0.246):
// M = −ρ g ∇ GZ, GZ = sin φ (GM + ½ BM tan² φ), with the box heeled about the waterline's
// centre so that ∇ is unchanged. Tolerance 1e-9 relative (exact clipping, round-off only).
TEST(Hydrostatic, WallSidedRightingMomentOfHeeledBox) {
  geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.rho = kRho;
  hp.gravity = kG;
  HydrostaticWrench h(hull, hp);
  const double T = kM / (kRho * kL * kB), vol = kM / kRho;
  const double BM = kB * kB / (12.0 * T), GM = 0.5 * T + BM - kKG;
  for (double phi : {0.05, 0.1, 0.2, 0.24}) {
    RigidState s;
    s.q = Quat(Eigen::AngleAxisd(phi, Vec3::UnitX()));
    s.x = s.q * Vec3(0.0, 0.0, kKG - T);  // rotate about the waterline centre (0, 0, 0)
    const Wrench w = h(s);
    const double GZ = std::sin(phi) * (GM + 0.5 * BM * std::tan(phi) * std::tan(phi));
    const double M_exact = -kRho * kG * vol * GZ;
    std::printf("[wall-sided] phi=%.2f volume %.9f (%.9f) M_x=%.6f N m (formula %.6f)\n", phi,
                h.submerged(s).volume, vol, w.torque.x(), M_exact);
    EXPECT_NEAR(h.submerged(s).volume, vol, 1e-12);
    EXPECT_NEAR(w.torque.x(), M_exact, 1e-9 * std::abs(M_exact));
    EXPECT_NEAR(w.force.z(), kRho * kG * vol, 1e-9 * kM * kG);
  }
}

// The damping is the water's: a dry hull moving at 1 m/s feels none (the hydrostatic model used
// to report −11.97 N at t = 0 of case 2a, before water entry); half the floating displacement
// under water gives half of D v, the full displacement and more give D v.
TEST(Hydrostatic, DampingActsOnTheWettedHullOnly) {
  geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.rho = kRho;
  hp.gravity = kG;
  hp.z_water = 0.0;
  hp.damping.diagonal() << 0, 20, 20, 2, 0, 2;
  hp.damping_volume = kM / kRho;
  HydrostaticWrench h(hull, hp);
  const double T = kM / (kRho * kL * kB);  // floating draft
  RigidState s;
  s.v = Vec3(0.0, 1.0, -0.5);
  s.omega = Vec3(0.3, 0.0, 0.0);
  s.x.z() = kKG + 0.01;  // keel 1 cm above the water
  const Wrench dry = h(s);
  EXPECT_EQ(dry.force.norm(), 0.0);
  EXPECT_EQ(dry.torque.norm(), 0.0);
  s.x.z() = kKG - 0.5 * T;  // half the floating draft
  const Wrench half = h(s);
  EXPECT_NEAR(half.force.y(), -0.5 * 20.0, 1e-9);
  EXPECT_NEAR(half.force.z(), kRho * kG * 0.5 * T * kL * kB + 0.5 * 20.0 * 0.5, 1e-6);
  s.x.z() = kKG - 1.5 * T;
  const Wrench deep = h(s);
  EXPECT_NEAR(deep.force.y(), -20.0, 1e-9);
  std::printf("[hydrostatic damping] dry F=%.3g, half-draft F_y=%.6f N, 1.5 drafts F_y=%.6f N\n", dry.force.norm(),
              half.force.y(), deep.force.y());
}
