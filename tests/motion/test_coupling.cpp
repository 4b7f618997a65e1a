// Velocity coupling (thesis 3.1.2, (3.7)) against a synthetic added-mass fluid
// W(V) = F_ext − M_a (V − Vⁿ)/δt: the plain iteration with ω = 1 diverges once m_a > m, ω-halving
// and Aitken converge, and the quasi-simultaneous variant converges in ≤ 5 iterations.
#include "geometry/box_hull.hpp"
#include "motion/coupling.hpp"
#include "motion/hydrostatic.hpp"
#include "motion/launch.hpp"
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace sl;
using namespace sl::motion;

namespace {
const BodyProperties kBody = BodyProperties::from_gyration(47.8, 0.170, 0.44, 0.44);
const double kDt = 1e-3;

Vec6 f_ext() {
  Vec6 f;
  f << 3.0, -40.0, 120.0, 2.5, -1.0, 0.7;
  return f;
}
Vec6 v_n() {
  Vec6 v;
  v << 0.01, 0.55, -0.3, 0.8, 0.02, -0.01;
  return v;
}

struct Result {
  CouplingReport rep;
  double err;  // relative error vs the exact solution of (M + M_a)(V − Vⁿ) = δt F_ext
};

Result run(const Mat6& Ma, CouplingOptions o) {
  const Mat6 M = kBody.generalised_mass(Quat::Identity());
  const Vec6 Vn = v_n(), F = f_ext();
  auto Wf = [&](const Vec6& V) -> Vec6 { return F - Ma * (V - Vn) / kDt; };
  auto Wb = [](const Vec6&) -> Vec6 { return Vec6::Zero(); };
  Vec6 V = Vn;  // the usual first guess: the old velocity
  Result r;
  r.rep = couple_velocity(M, Vn, kDt, Wf, Wb, V, o);
  const Vec6 exact = Vn + (M + Ma).ldlt().solve(kDt * F);
  r.err = (V - exact).norm() / exact.norm();
  return r;
}

// A full, symmetric positive definite 6×6 added mass with sway–roll, heave–pitch couplings etc.,
// scaled so that its "mass ratio" (largest eigenvalue of M⁻¹ M_a) is r.
Mat6 full_added_mass(double r) {
  const Mat6 M = kBody.generalised_mass(Quat::Identity());
  Mat6 A;
  A << 1.0, 0.1, 0.0, 0.05, 0.2, 0.1,
       0.1, 1.6, 0.2, 0.6, 0.0, 0.1,
       0.0, 0.2, 2.2, 0.1, 0.4, 0.0,
       0.05, 0.6, 0.1, 1.1, 0.1, 0.2,
       0.2, 0.0, 0.4, 0.1, 1.3, 0.1,
       0.1, 0.1, 0.0, 0.2, 0.1, 0.7;
  const Mat6 Ms = M.diagonal().cwiseSqrt().asDiagonal();
  const Mat6 Ma = Ms * A * Ms;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat6> es(Ma, M);
  return Ma * (r / es.eigenvalues().maxCoeff());
}
}  // namespace

// Must show 7a: (3.7) with ω = 1 (no halving): the error is multiplied by −m_a/m per iteration,
// so it diverges for m_a/m = 2, 5, 10 and converges for 0.1, 0.5.
TEST(Coupling, PlainIterationDivergesOnceAddedMassExceedsMass) {
  const Mat6 M = kBody.generalised_mass(Quat::Identity());
  for (double r : {0.1, 0.5, 2.0, 5.0, 10.0}) {
    CouplingOptions o;
    o.method = CouplingMethod::relaxed;
    o.omega_min = 1.0;  // no halving
    o.max_iter = 60;
    const Result res = run(r * M, o);
    std::printf("[coupling plain w=1] m_a/m=%5.1f converged=%d iterations=%d rel err=%.2e\n", r,
                res.rep.converged, res.rep.iterations, res.err);
    if (r < 1.0) {
      EXPECT_TRUE(res.rep.converged);
      EXPECT_LT(res.err, 1e-8);
    } else {
      EXPECT_FALSE(res.rep.converged);
      EXPECT_GT(res.err, 1.0);
    }
  }
}

// Must show 7b: ω-halving (thesis) and Aitken Δ² converge for m_a/m in [0.1, 10] to the 1e-10
// velocity tolerance, with M_a = r M and with the full 6×6 M_a; error vs the exact solution
// < 1e-8 relative.
TEST(Coupling, OmegaHalvingAndAitkenConverge) {
  const Mat6 M = kBody.generalised_mass(Quat::Identity());
  for (bool full : {false, true})
    for (double r : {0.1, 0.5, 1.0, 2.0, 5.0, 10.0}) {
      for (CouplingMethod m : {CouplingMethod::relaxed, CouplingMethod::aitken}) {
        CouplingOptions o;
        o.method = m;
        o.max_iter = 2000;
        const Result res = run(full ? full_added_mass(r) : Mat6(r * M), o);
        std::printf("[coupling %s %s] m_a/m=%5.1f iterations=%d halvings=%d omega=%.4f rel err=%.2e\n",
                    m == CouplingMethod::relaxed ? "halving" : "aitken ", full ? "full6x6" : "diag   ", r,
                    res.rep.iterations, res.rep.halvings, res.rep.omega, res.err);
        EXPECT_TRUE(res.rep.converged);
        EXPECT_LT(res.err, 1e-8);
      }
    }
}

// Must show 7c: quasi-simultaneous (M + M̃ on the left, Aitken on the remainder, M̃ rescaled by
// the secant fit) with M̃ = c M_a, c ∈ {0.5, 0.75, 1.25, 1.5}, for m_a/m ∈ [0.1, 10], diagonal
// (M_a = r M) and full 6×6 M_a: converged to 1e-10 in ≤ 5 iterations, error < 1e-8.
TEST(Coupling, QuasiSimultaneousConvergesInAtMostFiveIterations) {
  const Mat6 M = kBody.generalised_mass(Quat::Identity());
  int worst = 0;
  for (bool full : {false, true}) {
    for (double r : {0.1, 0.3, 1.0, 3.0, 10.0}) {
      const Mat6 Ma = full ? full_added_mass(r) : Mat6(r * M);
      for (double c : {0.5, 0.75, 1.25, 1.5}) {
        CouplingOptions o;
        o.method = CouplingMethod::quasi_simultaneous;
        o.added_mass = c * Ma;
        const Result res = run(Ma, o);
        std::printf("[coupling QS %s] m_a/m=%5.1f estimate=%.2f m_a: iterations=%d scale=%.6f rel err=%.2e\n",
                    full ? "full6x6" : "diag   ", r, c, res.rep.iterations, res.rep.scale, res.err);
        EXPECT_TRUE(res.rep.converged);
        EXPECT_LE(res.rep.iterations, 5);
        EXPECT_LT(res.err, 1e-8);
        worst = std::max(worst, res.rep.iterations);
      }
    }
  }
  std::printf("[coupling QS] worst iteration count %d\n", worst);
}

// Not a scalar multiple: the estimate has the right diagonal ±50 % per entry but no couplings.
// Aitken on the remainder then needs more iterations (reported; asserted < 40); the multi-secant
// remainder (least-squares Jacobian correction from this step's pairs, exact on their span for a
// linear response: the 7th update is exact in 6 DOFs, the 8th sees no change) needs ≤ 8.
TEST(Coupling, QuasiSimultaneousWithStructurallyWrongEstimate) {
  for (double r : {0.1, 1.0, 10.0}) {
    const Mat6 Ma = full_added_mass(r);
    Mat6 est = Mat6::Zero();
    for (int i = 0; i < 6; ++i) est(i, i) = Ma(i, i) * (i % 2 ? 1.5 : 0.5);
    for (bool ms : {false, true}) {
      CouplingOptions o;
      o.method = CouplingMethod::quasi_simultaneous;
      o.added_mass = est;
      o.multi_secant = ms;
      const Result res = run(Ma, o);
      std::printf("[coupling QS diag-only estimate, %s] m_a/m=%5.1f iterations=%d rel err=%.2e\n",
                  ms ? "multi-secant" : "Aitken      ", r, res.rep.iterations, res.err);
      EXPECT_TRUE(res.rep.converged);
      EXPECT_LE(res.rep.iterations, ms ? 8 : 39);
      EXPECT_LT(res.err, 1e-8);
    }
  }
}

// The multi-secant variant also meets the ≤ 5 bound of 7c (scalar-multiple estimates).
TEST(Coupling, MultiSecantWithScaledEstimate) {
  for (double r : {0.1, 1.0, 10.0})
    for (double c : {0.5, 1.5}) {
      const Mat6 Ma = full_added_mass(r);
      CouplingOptions o;
      o.method = CouplingMethod::quasi_simultaneous;
      o.added_mass = c * Ma;
      o.multi_secant = true;
      const Result res = run(Ma, o);
      std::printf("[coupling QS multi-secant full6x6] m_a/m=%5.1f estimate=%.2f m_a: iterations=%d err=%.2e\n",
                  r, c, res.rep.iterations, res.err);
      EXPECT_LE(res.rep.iterations, 5);
      EXPECT_LT(res.err, 1e-8);
    }
}

// Per-step counts in the launch API: a floating case-2a box (phase 3, started heeled 0.1 rad and
// 2 cm too deep, so it rolls and heaves) coupled step by step to a synthetic fluid =
// hydrostatics − M_a (V − Vⁿ)/δt, M_a full 6×6 with m_a/m = 0.1, 1, 10, estimate 0.5 or 1.5 M_a,
// δt = 1 ms, 100 steps: every step converges in ≤ 5 iterations (asserted; counts printed).
TEST(Coupling, LaunchCoupledStepsReportIterations) {
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = 0.0;
  HydrostaticWrench hydro(hull, hp);
  for (double r : {0.1, 1.0, 10.0})
    for (double c : {0.5, 1.5}) {
      LaunchParams p;
      p.body = kBody;
      p.start_free = true;
      p.free_start.x = Vec3(0.0, 0.5, 0.162 - 0.058 - 0.02);
      p.free_start.q = Quat(Eigen::AngleAxisd(-0.1, Vec3::UnitX()));
      p.free_start.v = Vec3(0.0, 0.3, 0.0);
      p.z_water = 0.0;
      p.coupling.method = CouplingMethod::quasi_simultaneous;
      const Mat6 Ma = full_added_mass(r);
      p.coupling.added_mass = c * Ma;
      Launch L(p, hull, hydro);
      std::vector<int> its;
      for (int n = 0; n < 100; ++n) {
        const Vec6 Vn = velocity6(L.state());
        L.step_coupled(kDt, [&](const RigidState& s) {
          return hydro(s) + wrench_from6(-Ma * (velocity6(s) - Vn) / kDt);
        });
        its.push_back(L.samples().back().iterations);
      }
      std::printf("[coupling launch QS] m_a/m=%4.1f estimate %.1f m_a, iterations per step:", r, c);
      for (std::size_t i = 0; i < its.size(); i += 5) std::printf(" %d", its[i]);
      std::printf(" (every 5th) max %d\n", *std::max_element(its.begin(), its.end()));
      for (int i : its) EXPECT_LE(i, 5);
      EXPECT_GT(std::abs(L.samples().back().phi_G - 0.1), 1e-3);  // it moved
    }
}
