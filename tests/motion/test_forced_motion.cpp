// Prescribed motion (motion/forced_motion.hpp): harmonic displacements and velocities against
// their formulas, the constant rotation about a fixed axis, the Euler-rate angular velocity against
// a central difference of q(t), the table's spline (through the rows, exact for cubics, C² at the
// knots, held after the end), and the ramp (C¹ at its end, the velocity its product rule).
#include "motion/forced_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

using namespace sl;
using namespace sl::motion;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

RigidState start_state() {
  RigidState s;
  s.x = Vec3(0.1, -0.2, 0.15);
  s.q = Quat(Eigen::AngleAxisd(0.3, Vec3(1.0, 2.0, -0.5).normalized()));
  s.v = Vec3(5.0, 5.0, 5.0);  // ignored: the motion is prescribed
  s.omega = Vec3(1.0, 1.0, 1.0);
  return s;
}

// The internal-frame angular velocity from a central difference of q(t): [ω]× = Ṙ Rᵀ, i.e.
// (0, ω) = 2 q̇ q*.
Vec3 omega_by_difference(const ForcedMotion& m, double t, double h) {
  Quat qp = m.at(t + h).q, qm = m.at(t - h).q;
  const Quat q = m.at(t).q;
  if (qp.dot(q) < 0.0) qp.coeffs() *= -1.0;
  if (qm.dot(q) < 0.0) qm.coeffs() *= -1.0;
  Quat q_dot;
  q_dot.coeffs() = (qp.coeffs() - qm.coeffs()) / (2.0 * h);
  return 2.0 * (q_dot * q.conjugate()).vec();
}

Vec3 velocity_by_difference(const ForcedMotion& m, double t, double h) {
  return (m.at(t + h).x - m.at(t - h).x) / (2.0 * h);
}

double angle_between(const Quat& a, const Quat& b) { return a.angularDistance(b); }

}  // namespace

// Translation: x = x₀ + a sin(2π t/T + φ), v = a (2π/T) cos(2π t/T + φ); no rotation. A pure roll
// (pitch, yaw) turns the start pose about the internal x (y, z) axis, ω along that axis.
TEST(ForcedMotion, HarmonicPositionAndVelocityMatchTheFormulas) {
  ForcedMotionSpec sp;
  sp.kind = ForcedMotionSpec::Kind::Harmonic;
  sp.amplitude = {0.01, -0.02, 0.03, 0.0, 0.0, 0.0};
  sp.period = {0.7, 1.1, 1.9, 1.0, 1.0, 1.0};
  sp.phase = {0.0, 0.4, -1.2, 0.0, 0.0, 0.0};
  const RigidState s0 = start_state();
  const ForcedMotion m(sp, s0);
  for (double t : {0.0, 0.013, 0.37, 1.0, 2.71, 10.3}) {
    const RigidState s = m.at(t);
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double w = kTwoPi / sp.period[k], arg = w * t + sp.phase[k];
      EXPECT_NEAR(s.x(i), s0.x(i) + sp.amplitude[k] * std::sin(arg), 1e-15) << t;
      EXPECT_NEAR(s.v(i), sp.amplitude[k] * w * std::cos(arg), 1e-14) << t;
    }
    EXPECT_LT(angle_between(s.q, s0.q), 1e-15);
    EXPECT_EQ(s.omega, Vec3::Zero());
  }
  for (int axis = 0; axis < 3; ++axis) {
    ForcedMotionSpec r;
    r.amplitude[static_cast<std::size_t>(3 + axis)] = 0.4;
    r.period[static_cast<std::size_t>(3 + axis)] = 1.3;
    r.phase[static_cast<std::size_t>(3 + axis)] = 0.2;
    const ForcedMotion mr(r, s0);
    const Vec3 e = Vec3::Unit(axis);
    for (double t : {0.0, 0.21, 0.9, 3.3}) {
      const double w = kTwoPi / 1.3, angle = 0.4 * std::sin(w * t + 0.2), rate = 0.4 * w * std::cos(w * t + 0.2);
      const RigidState s = mr.at(t);
      EXPECT_LT(angle_between(s.q, Quat(Eigen::AngleAxisd(angle, e)) * s0.q), 1e-15) << axis << " " << t;
      EXPECT_LT((s.omega - rate * e).norm(), 1e-14) << axis << " " << t;
      EXPECT_EQ(s.x, s0.x);
      EXPECT_EQ(s.v, Vec3::Zero());
    }
  }
}

// Constant kind: x = x₀ + v t and q = exp(ω t) q₀, the rotation by |ω| t about the fixed axis
// ω/|ω| (so q(t₁ + t₂) = exp(ω t₂) q(t₁)); v and ω constant.
TEST(ForcedMotion, ConstantVelocityRotatesAboutAFixedAxis) {
  ForcedMotionSpec sp;
  sp.kind = ForcedMotionSpec::Kind::Constant;
  sp.velocity = Vec3(0.1, 0.0, -0.05);
  sp.omega = Vec3(0.3, -0.2, 0.5);
  const RigidState s0 = start_state();
  const ForcedMotion m(sp, s0);
  const double w = sp.omega.norm();
  const Vec3 n = sp.omega / w;
  for (double t : {0.0, 0.5, 2.0, 17.0}) {
    const RigidState s = m.at(t);
    EXPECT_LT((s.x - (s0.x + sp.velocity * t)).norm(), 1e-15);
    EXPECT_LT(angle_between(s.q, Quat(Eigen::AngleAxisd(w * t, n)) * s0.q), 1e-14) << t;
    EXPECT_LT((s.v - sp.velocity).norm(), 1e-16);
    EXPECT_LT((s.omega - sp.omega).norm(), 1e-16);
    // The axis is fixed in the internal frame: the body point on it through G does not move.
    const Quat q1 = m.at(t).q, q2 = m.at(t + 0.7).q;
    EXPECT_LT(angle_between(q2, Quat(Eigen::AngleAxisd(w * 0.7, n)) * q1), 1e-14);
    EXPECT_LT((omega_by_difference(m, t + 1.0, 1e-5) - sp.omega).norm(), 1e-9);
  }
  // No rotation: q stays q₀.
  ForcedMotionSpec tr = sp;
  tr.omega = Vec3::Zero();
  EXPECT_LT(angle_between(ForcedMotion(tr, s0).at(3.0).q, s0.q), 1e-16);
}

// ω from the Euler rates, ω = ψ̇ e_z + θ̇ Rz(ψ) e_y + φ̇ Rz(ψ) Ry(θ) e_x, against 2 q̇ q* by a
// central difference (h = 1e-5: truncation ~ h² |q'''| ~ 1e-9, round-off ~ 1e-16/h): to 1e-7, at
// large angles, with a ramp, for the harmonic and the table kinds; v against a difference of x.
TEST(ForcedMotion, EulerRateOmegaMatchesDifferenceOfQuaternion) {
  ForcedMotionSpec sp;
  sp.amplitude = {0.02, 0.01, -0.03, 0.5, -0.4, 0.7};
  sp.period = {0.9, 1.1, 1.3, 1.7, 0.8, 2.3};
  sp.phase = {0.1, 0.2, 0.3, 0.4, 1.5, -0.6};
  sp.ramp = 0.6;
  const RigidState s0 = start_state();
  const ForcedMotion m(sp, s0);
  const double h = 1e-5;
  double worst = 0.0, worst_v = 0.0, largest = 0.0;
  for (double t = 0.05; t < 5.0; t += 0.0973) {
    worst = std::max(worst, (m.at(t).omega - omega_by_difference(m, t, h)).norm());
    worst_v = std::max(worst_v, (m.at(t).v - velocity_by_difference(m, t, h)).norm());
    largest = std::max(largest, m.at(t).omega.norm());
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_LT(worst_v, 1e-8);
  EXPECT_GT(largest, 1.0);  // the motion is not trivial

  ForcedMotionSpec tb;
  tb.kind = ForcedMotionSpec::Kind::Table;
  tb.table = {{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
              {0.3, 0.01, 0.0, -0.01, 0.2, -0.1, 0.3},
              {0.7, 0.02, 0.01, 0.0, 0.6, 0.2, -0.2},
              {1.2, 0.0, 0.02, 0.01, -0.3, 0.5, 0.1},
              {2.0, -0.01, 0.0, 0.0, 0.1, 0.0, 0.9}};
  const ForcedMotion mt(tb, s0);
  worst = worst_v = 0.0;
  for (double t = 0.01; t < 1.99; t += 0.0417) {
    worst = std::max(worst, (mt.at(t).omega - omega_by_difference(mt, t, h)).norm());
    worst_v = std::max(worst_v, (mt.at(t).v - velocity_by_difference(mt, t, h)).norm());
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_LT(worst_v, 1e-8);
}

// The table: the spline passes through every row, reproduces a cubic (per column, non-uniform
// t) with its derivative, is C² at the knots, holds the last row at rest after the table ends and
// the first before it; two rows give a straight line, three the parabola.
TEST(ForcedMotion, TableSplineThroughRowsExactForCubics) {
  auto cubic = [](int col, double t) {
    const double c[4] = {0.01 * col, 0.02 - 0.003 * col, -0.01 * col, 0.004 + 0.001 * col};
    return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
  };
  auto cubic_rate = [](int col, double t) {
    const double c[4] = {0.01 * col, 0.02 - 0.003 * col, -0.01 * col, 0.004 + 0.001 * col};
    return c[1] + t * (2.0 * c[2] + 3.0 * t * c[3]);
  };
  const std::vector<double> knots = {0.0, 0.1, 0.35, 0.5, 0.9, 1.0, 1.6, 2.2, 2.3, 3.0};
  ForcedMotionSpec sp;
  sp.kind = ForcedMotionSpec::Kind::Table;
  for (double t : knots) {
    std::array<double, 7> row{t};
    for (int col = 1; col <= 6; ++col) row[static_cast<std::size_t>(col)] = cubic(col, t);
    sp.table.push_back(row);
  }
  const RigidState s0 = start_state();
  const ForcedMotion m(sp, s0);
  for (const auto& row : sp.table) {
    const auto d = m.displacement(row[0]);
    for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(d[k], row[k + 1], 1e-15) << row[0];
  }
  for (double t = 0.0; t <= 3.0; t += 0.01) {
    const auto d = m.displacement(t);
    for (int col = 1; col <= 6; ++col) EXPECT_NEAR(d[static_cast<std::size_t>(col - 1)], cubic(col, t), 1e-14) << t;
    const RigidState s = m.at(t);
    if (t > 0.0 && t < 3.0) {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.v(i), cubic_rate(i + 1, t), 1e-13) << t;
    }
  }
  // After the table: the last row, at rest; before 0: the first row.
  const RigidState late = m.at(5.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(late.x(i), s0.x(i) + cubic(i + 1, 3.0), 1e-15);
  EXPECT_EQ(late.v, Vec3::Zero());
  EXPECT_EQ(late.omega, Vec3::Zero());
  EXPECT_EQ(m.at(-1.0).v, Vec3::Zero());

  // C² at the knots of a table that is no polynomial: the one-sided differences of v agree to
  // O(h) (the third derivative jumps there), the velocity itself is continuous.
  ForcedMotionSpec rough;
  rough.kind = ForcedMotionSpec::Kind::Table;
  rough.table = {{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},    {0.2, 0.01, -0.02, 0.03, 0.0, 0.0, 0.0},
                 {0.5, -0.01, 0.01, 0.0, 0.0, 0.0, 0.0}, {0.6, 0.02, 0.0, -0.02, 0.0, 0.0, 0.0},
                 {1.1, 0.0, 0.03, 0.01, 0.0, 0.0, 0.0},  {1.5, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0}};
  const ForcedMotion mr(rough, s0);
  const double h = 1e-6;
  for (std::size_t k = 1; k + 1 < rough.table.size(); ++k) {
    const double tk = rough.table[k][0];
    const Vec3 v0 = mr.at(tk).v, vl = mr.at(tk - h).v, vr = mr.at(tk + h).v;
    EXPECT_LT((vr - vl).norm(), 1e-4) << tk;  // continuous velocity: a change of O(h)
    const Vec3 acc_l = (v0 - vl) / h, acc_r = (vr - v0) / h;
    EXPECT_LT((acc_r - acc_l).norm(), 1e-3 * std::max(1.0, acc_l.norm())) << tk;  // continuous acceleration
  }

  // Two rows: a straight line; three: the parabola through them.
  ForcedMotionSpec two;
  two.kind = ForcedMotionSpec::Kind::Table;
  two.table = {{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, {2.0, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0}};
  EXPECT_NEAR(ForcedMotion(two, s0).at(0.5).x(0) - s0.x(0), 0.05, 1e-16);
  EXPECT_NEAR(ForcedMotion(two, s0).at(0.5).v(0), 0.1, 1e-15);
  ForcedMotionSpec three;
  three.kind = ForcedMotionSpec::Kind::Table;
  three.table = {
      {0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0}, {0.5, 0.75, 0.0, 0.0, 0.0, 0.0, 0.0}, {2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
  for (double t : {0.25, 1.0, 1.7}) {  // 1 - t + t²
    EXPECT_NEAR(ForcedMotion(three, s0).displacement(t)[0], 1.0 - t + t * t, 1e-15) << t;
    EXPECT_NEAR(ForcedMotion(three, s0).at(t).v(0), -1.0 + 2.0 * t, 1e-14) << t;
  }
}

// The ramp r = s³(10 − 15 s + 6 s²): the pose at t = 0 is the start pose, at rest, even for a
// phase that starts the harmonic motion displaced; r and r' are continuous at t = ramp (C¹: v
// from both sides agree to O(ε)), the velocity includes ṙ d (matches a difference of x).
TEST(ForcedMotion, RampStartsAtRestAndIsC1AtItsEnd) {
  EXPECT_EQ(ramp_value(0.0, 0.8), 0.0);
  EXPECT_EQ(ramp_rate(0.0, 0.8), 0.0);
  EXPECT_EQ(ramp_value(0.8, 0.8), 1.0);
  EXPECT_EQ(ramp_rate(0.8, 0.8), 0.0);
  EXPECT_EQ(ramp_value(2.0, 0.8), 1.0);
  EXPECT_EQ(ramp_value(-1.0, 0.8), 0.0);
  EXPECT_NEAR(ramp_value(0.4, 0.8), 0.5, 1e-16);  // symmetric about the middle
  EXPECT_EQ(ramp_value(0.3, 0.0), 1.0);           // no ramp
  EXPECT_EQ(ramp_rate(0.3, 0.0), 0.0);
  const double eps = 1e-7;
  EXPECT_NEAR((ramp_value(0.4 + eps, 0.8) - ramp_value(0.4 - eps, 0.8)) / (2 * eps), ramp_rate(0.4, 0.8), 1e-7);
  // r'' = 0 at both ends: r' grows like s² from 0 and falls like (1 − s)² to 0.
  EXPECT_LT(ramp_rate(0.8 - 1e-4, 0.8), 1e-6);

  ForcedMotionSpec sp;
  sp.amplitude = {0.0, 0.02, 0.05, 0.3, 0.0, 0.0};
  sp.period = {1.0, 0.9, 1.2, 1.1, 1.0, 1.0};
  sp.phase = {0.0, 1.0, 0.5, -0.7, 0.0, 0.0};
  sp.ramp = 0.8;
  const RigidState s0 = start_state();
  const ForcedMotion m(sp, s0);
  const RigidState a = m.at(0.0);
  EXPECT_EQ(a.x, s0.x);
  EXPECT_LT(angle_between(a.q, s0.q), 1e-16);
  EXPECT_EQ(a.v, Vec3::Zero());
  EXPECT_EQ(a.omega, Vec3::Zero());
  const double e = 1e-7;
  const RigidState l = m.at(0.8 - e), r = m.at(0.8 + e);
  EXPECT_LT((r.x - l.x).norm(), 1e-7);
  EXPECT_LT((r.v - l.v).norm(), 1e-5);  // O(e |v̇|), |v̇| ~ 1 m/s²; a kink of r would jump by O(0.1)
  EXPECT_LT((r.omega - l.omega).norm(), 1e-5);
  // Past the ramp: the plain harmonic motion.
  const double t = 2.3, w = kTwoPi / 1.2;
  EXPECT_NEAR(m.at(t).x(2), s0.x(2) + 0.05 * std::sin(w * t + 0.5), 1e-15);
  EXPECT_NEAR(m.at(t).v(2), 0.05 * w * std::cos(w * t + 0.5), 1e-14);
  // Inside the ramp the velocity is ṙ d + r ḋ.
  for (double tr : {0.1, 0.4, 0.7}) EXPECT_LT((m.at(tr).v - velocity_by_difference(m, tr, 1e-5)).norm(), 1e-8) << tr;
  // The constant kind with a ramp: x = x₀ + r v t, v = (ṙ t + r) v.
  ForcedMotionSpec c;
  c.kind = ForcedMotionSpec::Kind::Constant;
  c.velocity = Vec3(0.0, 0.2, 0.0);
  c.omega = Vec3(0.0, 0.0, 0.4);
  c.ramp = 0.5;
  const ForcedMotion mc(c, s0);
  for (double tc : {0.1, 0.3, 0.6}) {
    EXPECT_LT((mc.at(tc).v - velocity_by_difference(mc, tc, 1e-5)).norm(), 1e-9) << tc;
    EXPECT_LT((mc.at(tc).omega - omega_by_difference(mc, tc, 1e-5)).norm(), 1e-8) << tc;
  }
  EXPECT_LT((mc.at(0.5 + e).v - mc.at(0.5 - e).v).norm(), 1e-6);
}

// Impossible specifications are refused at construction.
TEST(ForcedMotion, InvalidSpecificationsThrow) {
  const RigidState s0;
  ForcedMotionSpec p;
  p.period[2] = 0.0;
  EXPECT_THROW(ForcedMotion(p, s0), std::invalid_argument);
  ForcedMotionSpec r;
  r.ramp = -1.0;
  EXPECT_THROW(ForcedMotion(r, s0), std::invalid_argument);
  ForcedMotionSpec n;
  n.amplitude[0] = std::nan("");
  EXPECT_THROW(ForcedMotion(n, s0), std::invalid_argument);
  ForcedMotionSpec t;
  t.kind = ForcedMotionSpec::Kind::Table;
  t.table = {{0.0, 0, 0, 0, 0, 0, 0}};
  EXPECT_THROW(ForcedMotion(t, s0), std::invalid_argument);  // one row
  t.table = {{0.1, 0, 0, 0, 0, 0, 0}, {0.2, 0, 0, 0, 0, 0, 0}};
  EXPECT_THROW(ForcedMotion(t, s0), std::invalid_argument);  // does not start at 0
  t.table = {{0.0, 0, 0, 0, 0, 0, 0}, {0.2, 0, 0, 0, 0, 0, 0}, {0.2, 0, 0, 0, 0, 0, 0}};
  EXPECT_THROW(ForcedMotion(t, s0), std::invalid_argument);  // t does not increase
  t.table = {{0.0, 0, 0, 0, 0, 0, 0}, {0.2, 0, 0, INFINITY, 0, 0, 0}};
  EXPECT_THROW(ForcedMotion(t, s0), std::invalid_argument);
  t.table = {{0.0, 0, 0, 0, 0, 0, 0}, {0.2, 0, 0, 0.1, 0, 0, 0}};
  EXPECT_NO_THROW(ForcedMotion(t, s0));
}
