// Phase 2 tilting (thesis (2.25)–(2.27), (2.38)–(2.43)): the contact constraint holds along a whole
// tilt of case 2a, and N agrees with an independent DAE formulation (Lagrange multiplier, z up,
// constraint n(κ)·(G − O) + H cos ω = 0 differentiated by hand in this file).
#include "geometry/box_hull.hpp"
#include "motion/hydrostatic.hpp"
#include "motion/launch.hpp"
#include "motion/phase2_tilt.hpp"
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <gtest/gtest.h>

using namespace sl;
using namespace sl::motion;

namespace {
// Independent DAE: unknowns (ÿ, z̈, φ̈, N) in a z-UP frame (zu = −z_thesis), φ as in the thesis.
// Constraint g = −y sin κ − zu cos κ + H cos ω = 0, κ = φ + ω; contact force N (a, b) at O with
// a = sin κ − μ cos κ, b = cos κ + μ sin κ (z up); torque about G in the φ sense: N (y b − zu a).
struct Dae {
  double m, I, grav, alpha, beta, H, mu;
  // returns (ÿ, z̈u, φ̈, N)
  Eigen::Vector4d solve(double y, double zu, double phi, double yd, double zud, double phid,
                        double Ry, double Rzu, double Mphi) const {
    const double om = alpha - beta, k = phi + om, sk = std::sin(k), ck = std::cos(k);
    const double a = sk - mu * ck, b = ck + mu * sk;
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    Eigen::Vector4d rhs;
    A(0, 0) = m;  A(0, 3) = -a;                         rhs[0] = Ry;
    A(1, 1) = m;  A(1, 3) = -b;                         rhs[1] = -m * grav + Rzu;
    A(2, 2) = I;  A(2, 3) = -(y * b - zu * a);          rhs[2] = Mphi;
    // ∇g · q̈ = −q̇ᵀ H_g q̇
    A(3, 0) = -sk;
    A(3, 1) = -ck;
    A(3, 2) = -y * ck + zu * sk;
    const double quad = 2.0 * yd * phid * (-ck) + 2.0 * zud * phid * sk + phid * phid * (y * sk + zu * ck);
    rhs[3] = -quad;
    return A.partialPivLu().solve(rhs);
  }
};

LaunchParams case2a() {
  LaunchParams p;
  p.body = BodyProperties::from_gyration(47.8, 0.170, 0.25 * 1.76, 0.25 * 1.76);
  p.KG = 0.162;
  p.alpha = std::atan(0.021 / 0.3);
  p.mu_M = 0.07;  // thesis 4.6: best fit
  p.V = 0.6;
  p.z_water = -1e3;  // dry tilt: no water
  p.rk.tol_abs = 1e-12;
  p.rk.tol_rel = 1e-12;
  p.project_constraint = false;  // measure the constraint, do not enforce it
  p.event_time_tol = 1e-12;
  return p;
}
}  // namespace

// Must show 2a/2b: along the whole tilt (phase 2, from the edge until the sleigh leaves it)
// |(2.38)| < 1e-8 m without projection (Cash–Karp, step doubling, tol 1e-12), and N from (2.43)
// equals the DAE's multiplier at the same states to 1e-8 relative (floor 1e-3 P as N → 0 when
// contact is lost). The DAE trajectory, integrated
// separately by RK4 (h = 2e-6 s dry, 1e-5 s wet), gives N within 1e-6 relative at the sample
// times. Once without water, once with the hydrostatic provider (the hull enters the water during
// the tilt, so R_y, R_z, M_x of (2.43) are exercised).
TEST(Tilt, ConstraintHoldsAndNormalForceMatchesDae) {
 for (bool wet : {false, true}) {
  LaunchParams p = case2a();
  geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = -0.006;  // case 2a water level: the hull enters the water while tilting
  const HydrostaticWrench hs(hull, hp);
  const WrenchFn hydro = [&](const RigidState& st) { return wet ? hs(st) : Wrench{}; };
  // loads in the DAE's frame (z up, φ toward the water) at a DAE state
  auto loads = [&](double y, double zu, double phi, double yd, double zud, double phid) {
    const RigidState st = from_thesis(PlanarState{y, -zu, phi, yd, -zud, phid}, p.edge, 0.0);
    const Wrench w = hydro(st);
    return Eigen::Vector3d(w.force.y(), w.force.z(), -w.torque.x());
  };
  Launch L(p, hull, hydro);
  L.run(1.0);
  const TiltGeometry g = L.tilt_geometry();
  const double I_x = p.body.inertia_body(0, 0);
  const Dae dae{p.body.mass, I_x, p.gravity, p.alpha, p.beta, g.H, p.mu_M};

  double worst_c = 0.0, worst_n = 0.0, worst_traj = 0.0, t_lost = -1.0;
  int n_tilt = 0;
  // separate DAE integration (RK4) in the thesis-frame variables, z up
  Eigen::Matrix<double, 6, 1> Y;  // y, zu, φ, ẏ, żu, φ̇
  bool started = false;
  double t_dae = 0.0;
  auto F = [&](const Eigen::Matrix<double, 6, 1>& X) {
    const Eigen::Vector3d R = loads(X[0], X[1], X[2], X[3], X[4], X[5]);
    const Eigen::Vector4d s = dae.solve(X[0], X[1], X[2], X[3], X[4], X[5], R[0], R[1], R[2]);
    Eigen::Matrix<double, 6, 1> d;
    d << X[3], X[4], X[5], s[0], s[1], s[2];
    return d;
  };
  for (const auto& e : L.events())
    if (e.kind == EventKind::contact_lost) t_lost = e.t;
  for (const auto& smp : L.samples()) {
    if (smp.phase != LaunchPhase::tilt) continue;
    const PlanarState ps = to_thesis(smp.state, p.edge);
    if (!started) {
      Y << ps.y, -ps.z, ps.phi, ps.yd, -ps.zd, ps.phid;
      t_dae = smp.t;
      started = true;
    }
    const double h = wet ? 1e-5 : 2e-6;
    while (t_dae < smp.t - 1e-15) {
      const double hh = std::min(h, smp.t - t_dae);
      const auto k1 = F(Y), k2 = F(Y + 0.5 * hh * k1), k3 = F(Y + 0.5 * hh * k2), k4 = F(Y + hh * k3);
      Y += hh / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      t_dae += hh;
    }
    ++n_tilt;
    if (std::getenv("SL_TILT_DEBUG")) {
      const Eigen::Vector3d Rd = loads(Y[0], Y[1], Y[2], Y[3], Y[4], Y[5]);
      const Eigen::Vector4d dd = dae.solve(Y[0], Y[1], Y[2], Y[3], Y[4], Y[5], Rd[0], Rd[1], Rd[2]);
      std::printf("t=%.6f N=%.9f N_dae_traj=%.9f y=%.9f ydae=%.9f phi=%.9f phidae=%.9f\n", smp.t, smp.N, dd[3], ps.y, Y[0], ps.phi, Y[2]);
    }
    worst_c = std::max(worst_c, std::abs(tilt_constraint(g, ps)));
    const TiltSolution ts = solve_tilt(g, p.body.mass, I_x, p.gravity, ps, to_thesis(hydro(smp.state)));
    const Eigen::Vector3d R = loads(ps.y, -ps.z, ps.phi, ps.yd, -ps.zd, ps.phid);
    const Eigen::Vector4d d = dae.solve(ps.y, -ps.z, ps.phi, ps.yd, -ps.zd, ps.phid, R[0], R[1], R[2]);
    // relative, with a floor of 1e-3 P where N passes through zero at the end of the tilt
    const double floor = 1e-3 * p.body.mass * p.gravity;
    worst_n = std::max(worst_n, std::abs(ts.N - d[3]) / std::max(std::abs(d[3]), floor));
    const Eigen::Vector3d Ry = loads(Y[0], Y[1], Y[2], Y[3], Y[4], Y[5]);
    const Eigen::Vector4d dt = dae.solve(Y[0], Y[1], Y[2], Y[3], Y[4], Y[5], Ry[0], Ry[1], Ry[2]);
    worst_traj = std::max(worst_traj, std::abs(ts.N - dt[3]) / std::max(std::abs(dt[3]), floor));
    EXPECT_NEAR(ts.N, smp.N, 1e-12 * std::abs(ts.N));
  }
  std::printf("[tilt %s] samples=%d  t_contact_lost=%.6f s  max|(2.38)|=%.3e m  max rel|N-N_dae|=%.3e"
              "  (separate DAE trajectory: %.3e)\n",
              wet ? "in water (hydrostatic)" : "dry", n_tilt, t_lost, worst_c, worst_n, worst_traj);
  ASSERT_GT(n_tilt, 20);
  ASSERT_GT(t_lost, 0.0);
  EXPECT_LT(worst_c, 1e-8);
  EXPECT_LT(worst_n, 1e-8);
  EXPECT_LT(worst_traj, 1e-6);
 }
}

// (2.43) with nonzero hydrodynamic loads and arbitrary states (incl. friction, initial heel β):
// N equals the DAE multiplier to 1e-10 relative, and the accelerations agree too.
TEST(Tilt, NormalForceWithLoadsMatchesDae) {
  const double m = 47.8, I = 1.38, grav = 9.81;
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double u = std::sin(1.3 * i + 0.2), w = std::cos(0.7 * i), z = std::sin(2.1 * i + 1.0);
    TiltGeometry g{0.07, 0.03 * w, 0.194 + 0.02 * u, 0.1 * (1 + z)};
    PlanarState ps;
    ps.y = 0.1 * u;
    ps.phi = 0.3 * w;
    ps.z = 0.0;
    ps.z -= tilt_constraint(g, ps);
    ps.yd = 0.6 + 0.2 * z;
    ps.phid = 1.5 * u * w;
    ps.zd = 0.0;
    ps.zd -= tilt_constraint_rate(g, ps);
    const PlanarLoads R{30.0 * z, -200.0 * (1 + u), 15.0 * w};
    const TiltSolution ts = solve_tilt(g, m, I, grav, ps, R);
    const Dae dae{m, I, grav, g.alpha, g.beta, g.H, g.mu_M};
    const Eigen::Vector4d d = dae.solve(ps.y, -ps.z, ps.phi, ps.yd, -ps.zd, ps.phid, R.R_y, -R.R_z, R.M_x);
    worst = std::max(worst, std::abs(ts.N - d[3]) / std::abs(d[3]));
    EXPECT_NEAR(ts.ydd, d[0], 1e-9 * (1 + std::abs(d[0])));
    EXPECT_NEAR(ts.zdd, -d[1], 1e-9 * (1 + std::abs(d[1])));
    EXPECT_NEAR(ts.phidd, d[2], 1e-9 * (1 + std::abs(d[2])));
  }
  std::printf("[tilt loads] max rel |N - N_dae| = %.3e over 200 states\n", worst);
  EXPECT_LT(worst, 1e-10);
}

// The signs of (2.40)–(2.41) as printed are not those of d²(2.38)/dt²: integrating with them, the
// contact constraint drifts by millimetres over the tilt (> 1e-4 m), while the derived signs keep
// it at 1e-8. This documents why motion/ deviates from the printed formula.
TEST(Tilt, PrintedSignsOf240And241ViolateTheConstraint) {
  const LaunchParams p = case2a();
  const TiltGeometry g{p.alpha, 0.0, p.KG + p.sleigh.h_s, p.mu_M};
  const double I_x = p.body.inertia_body(0, 0);
  for (bool literal : {false, true}) {
    const OdeRhs f = [&](double, const OdeVec& y) {
      PlanarState ps{y[0], y[1], y[2], y[3], y[4], y[5]};
      const TiltSolution s = solve_tilt(g, p.body.mass, I_x, p.gravity, ps, PlanarLoads{}, literal);
      OdeVec d(6);
      d << y[3], y[4], y[5], s.ydd, s.zdd, s.phidd;
      return d;
    };
    PlanarState ps;
    ps.phi = 0.0;
    ps.z -= tilt_constraint(g, ps);
    ps.yd = p.V * std::cos(p.alpha);
    ps.zd = p.V * std::sin(p.alpha);
    OdeVec y(6);
    y << ps.y, ps.z, ps.phi, ps.yd, ps.zd, ps.phid;
    AdaptiveOptions o;
    o.tol_abs = o.tol_rel = 1e-12;
    integrate_adaptive(f, 0.0, 0.3, y, 1e-3, o);
    const double c = std::abs(tilt_constraint(g, PlanarState{y[0], y[1], y[2], y[3], y[4], y[5]}));
    std::printf("[tilt] %s signs: |(2.38)| after 0.3 s = %.3e m\n", literal ? "printed" : "derived", c);
    if (literal) EXPECT_GT(c, 1e-4);
    else EXPECT_LT(c, 1e-8);
  }
}
