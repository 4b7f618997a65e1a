// A prescribed rigid-body motion of the hull (run.model = "forced", issue 11 item 4): the pose and
// velocities at any time from a displacement d(t) = (x, y, z, roll, pitch, yaw) of the start pose,
// harmonic per degree of freedom, at constant velocity, or a C² spline through a table; the
// forced-oscillation test of a hull (added mass and damping: motion/harmonic_fit.hpp).
#pragma once
#include "geometry/rigid.hpp"

#include <array>
#include <vector>

namespace sl::motion {

struct ForcedMotionSpec {
  enum class Kind { Constant, Harmonic, Table };
  Kind kind = Kind::Harmonic;
  // Constant: x = x₀ + v t, q = exp(ω t) q₀ (a rotation about the fixed axis ω through G).
  Vec3 velocity = Vec3::Zero();  // m/s, internal frame
  Vec3 omega = Vec3::Zero();     // rad/s, internal frame
  // Harmonic: d_i = a_i sin(2π t/T_i + φ_i), i = x, y, z (m), roll, pitch, yaw (rad).
  std::array<double, 6> amplitude{};
  std::array<double, 6> period{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};  // s, > 0
  std::array<double, 6> phase{};                               // rad
  // Table: rows (t, x, y, z, roll, pitch, yaw), t[0] = 0, t strictly increasing, ≥ 2 rows.
  std::vector<std::array<double, 7>> table;
  // Smooth start: d(t) is multiplied by r(t) = s³(10 − 15 s + 6 s²), s = min(t/ramp, 1) (C²:
  // r, r', r'' are 0 at s = 0 and r = 1, r' = r'' = 0 at s = 1). 0: no ramp.
  double ramp = 0.0;  // s
};

// The motion from a start state. The displacement d(t) acts on the start pose x₀, q₀:
//   x(t) = x₀ + r(t) d_xyz(t),  q(t) = R(r(t) d_rpy(t)) q₀,  R(φ, θ, ψ) = Rz(ψ) Ry(θ) Rx(φ)
// about the internal-frame axes through G (roll first, then pitch, then yaw; for the constant kind
// R = exp(r(t) ω t), the rotation by |ω| r t about ω/|ω|). The velocities are the exact time
// derivatives (product rule with the ramp): v = d/dt x, and ω from the Euler rates,
//   ω = ψ̇ e_z + θ̇ Rz(ψ) e_y + φ̇ Rz(ψ) Ry(θ) e_x    (Ṙ Rᵀ = [ω]×, internal frame).
// Table: per column the not-a-knot cubic spline through the rows (C², exact for a cubic: a natural
// spline, S'' = 0 at the ends, is exact only for straight lines and bends the ends), its exact
// derivative for the velocities. Before t = 0 the first row, after the last row's t the last row,
// both with zero velocity: the hull stops at the table's end (a jump of its velocity unless the
// table ends at rest). The start state's own velocities are ignored.
class ForcedMotion {
 public:
  // Throws std::invalid_argument for a period ≤ 0, a negative ramp, a non-finite value or a table
  // that is shorter than 2 rows, does not start at t = 0 or whose t does not increase strictly.
  ForcedMotion(ForcedMotionSpec spec, const RigidState& start);
  RigidState at(double t) const;                       // pose, v and ω at t
  std::array<double, 6> displacement(double t) const;  // r(t) d(t): x, y, z (m), roll, pitch, yaw (rad)
  const ForcedMotionSpec& spec() const { return spec_; }
  const RigidState& start() const { return start_; }

 private:
  // d(t) and ḋ(t) before the ramp.
  void raw(double t, std::array<double, 6>& d, std::array<double, 6>& d_dot) const;
  ForcedMotionSpec spec_;
  RigidState start_;
  std::array<std::vector<double>, 6> second_;  // table: spline second derivatives per column
};

// The ramp r(t) = s³(10 − 15 s + 6 s²), s = clamp(t/ramp, 0, 1), and its derivative dr/dt
// (r = 1, dr/dt = 0 for ramp = 0).
double ramp_value(double t, double ramp);
double ramp_rate(double t, double ramp);

}  // namespace sl::motion
