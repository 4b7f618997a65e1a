// Phase 3 free motion (thesis (2.28)–(2.33) generalised with quaternions, full inertia tensor and
// gyroscopic terms): torque-free tumbling about the intermediate axis conserves energy and angular
// momentum; small-angle motion under constant loads reduces to (2.28)–(2.33).
#include "motion/phase3_free.hpp"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace sl;
using namespace sl::motion;

namespace {
OdeRhs free_rhs(const BodyProperties& b, const Wrench& w, const Vec3& g) {
  return [=](double, const OdeVec& y) {
    const RigidState s = unpack_state(y);
    return state_derivative(s, free_acceleration(b, s, w, g));
  };
}
}  // namespace

// Must show 3a: I = diag(1, 2, 3) kg·m², ω(0) = (0.05, 1, 0.05) rad/s about (mostly) the
// intermediate axis: the body flips (ω_y in body axes changes sign) periodically. Over 100 flip
// periods (measured), E and |L| (and each component of L in the internal frame) stay constant to
// 1e-8 relative (Cash–Karp with step doubling, tol 1e-12; the integrator's error, not round-off,
// dominates, and 1e-8 is the requirement of issue 5).
TEST(FreeMotion, IntermediateAxisConservesEnergyAndMomentumOver100Periods) {
  BodyProperties b;
  b.mass = 1.0;
  b.inertia_body = Vec3(1.0, 2.0, 3.0).asDiagonal();
  RigidState s;
  s.omega = Vec3(0.05, 1.0, 0.05);
  s.v = Vec3(0.1, 0.0, 0.0);
  const double E0 = kinetic_energy(b, s);
  const Vec3 L0 = angular_momentum(b, s);
  OdeVec y = pack_state(s);
  AdaptiveOptions o;
  o.tol_abs = 1e-12;
  o.tol_rel = 1e-12;
  o.weights = default_state_weights();
  const OdeRhs f = free_rhs(b, Wrench{}, Vec3::Zero());
  const OdeFixup fix = [](OdeVec& v) { normalise_quaternion(v); };
  double t = 0.0, dt = 1e-2, t_first = -1.0, t_last = -1.0;
  int sign_changes = 0, steps = 0;
  double prev_wy = 1.0, worst_E = 0.0, worst_L = 0.0;
  while (sign_changes < 201 && t < 1e5) {
    const AdaptiveReport r = adaptive_step(f, t, y, dt, o, fix);
    dt = r.dt_next;
    ++steps;
    const RigidState c = unpack_state(y);
    const double wy = (c.q.conjugate() * c.omega).y();  // body-frame ω_y
    if ((wy > 0) != (prev_wy > 0)) {
      ++sign_changes;
      if (sign_changes == 1) t_first = t;
      t_last = t;
    }
    prev_wy = wy;
    worst_E = std::max(worst_E, std::abs(kinetic_energy(b, c) - E0) / E0);
    worst_L = std::max(worst_L, (angular_momentum(b, c) - L0).norm() / L0.norm());
  }
  const double period = 2.0 * (t_last - t_first) / (sign_changes - 1);
  std::printf("[intermediate axis] flip period %.4f s, %d flips over %.1f s in %d steps: "
              "max rel dE=%.3e  max rel |dL|=%.3e\n",
              period, sign_changes, t, steps, worst_E, worst_L);
  ASSERT_GE(sign_changes, 201);  // 100 full periods (two flips each)
  EXPECT_GT(period, 5.0);        // a real tumbling period, not a rotation period (2π/|ω| ≈ 6.3 s)
  EXPECT_LT(worst_E, 1e-8);
  EXPECT_LT(worst_L, 1e-8);
}

// Must show 3b: small angles. Constant force F and torque M (internal frame) on the case 2a body
// (I from i_x = 0.17, i_y = i_z = 0.44 m) from rest: (2.28)–(2.33) give x = F t²/2m and the angles
// (φ, θ, ψ) = M_i t²/(2 I_i). The translation agrees to round-off (1e-12 m); the rotation vector of
// the full quaternion solution differs from the linear angles by a relative O(ε) (gyroscopic and
// inertia-rotation terms are second order): below 2ε, and halving ε halves it (ratio 2 ± 10 %).
TEST(FreeMotion, SmallAngleMotionReproduces228To233) {
  const BodyProperties b = BodyProperties::from_gyration(47.8, 0.170, 0.44, 0.44);
  double prev_rel = 0.0;
  for (double eps : {4e-3, 2e-3, 1e-3}) {
    const double T = 1.0;
    const Vec3 Ii = b.inertia_body.diagonal();
    const Vec3 M = Vec3(1.0, -0.7, 0.4).cwiseProduct(Ii) * (2.0 * eps / (T * T));
    const Vec3 F(3.0, -2.0, 5.0);
    Wrench w;
    w.force = F;
    w.torque = M;
    OdeVec y = pack_state(RigidState{});
    AdaptiveOptions o;
    o.tol_abs = o.tol_rel = 1e-13;
    integrate_adaptive(free_rhs(b, w, Vec3::Zero()), 0.0, T, y, 1e-2, o,
                       [](OdeVec& v) { normalise_quaternion(v); });
    const RigidState s = unpack_state(y);
    const Vec3 x_lin = F / b.mass * 0.5 * T * T;
    const Vec3 ang_lin = M.cwiseQuotient(Ii) * 0.5 * T * T;
    const Eigen::AngleAxisd aa(s.q);
    const Vec3 ang = aa.angle() * aa.axis();
    const double rel = (ang - ang_lin).norm() / ang_lin.norm();
    std::printf("[small angle] eps=%.0e |x - x_lin|=%.2e m  rel |angles - (2.31-2.33)|=%.3e (%.3f eps)\n",
                eps, (s.x - x_lin).norm(), rel, rel / eps);
    EXPECT_LT((s.x - x_lin).norm(), 1e-12);
    EXPECT_LT(rel, 2.0 * eps);
    if (prev_rel > 0.0) {
      EXPECT_NEAR(prev_rel / rel, 2.0, 0.2);
    }
    prev_rel = rel;
  }
}
