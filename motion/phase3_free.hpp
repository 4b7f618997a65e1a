// Phase 3: free 6-DOF rigid-body motion, the generalisation of thesis (2.28)–(2.33) with a unit
// quaternion and the full inertia tensor: m v̇ = F + m g, d(Iω)/dt = M ⇒ I ω̇ = M − ω × (I ω),
// q̇ = ½ (0, ω) ⊗ q (ω in the internal frame). Also the 13-component state vector for Cash–Karp.
#pragma once
#include "geometry/rigid.hpp"
#include "motion/body.hpp"
#include "motion/cash_karp.hpp"

namespace sl::motion {

// State vector layout: x(0..2), q = (w, x, y, z)(3..6), v(7..9), ω(10..12).
constexpr int kStateSize = 13;
OdeVec pack_state(const RigidState& s);
RigidState unpack_state(const OdeVec& y);
void normalise_quaternion(OdeVec& y);
// Weights for the adaptive error norm: quaternion components count like an angle (rad).
OdeVec default_state_weights();

// q̇ for angular velocity ω (internal frame).
Quat quaternion_rate(const Quat& q, const Vec3& omega);

struct Acceleration {
  Vec3 v_dot = Vec3::Zero();      // m/s²
  Vec3 omega_dot = Vec3::Zero();  // rad/s²
};

// Free motion under the external wrench w (about the CoG, gravity NOT included) and gravity g.
Acceleration free_acceleration(const BodyProperties& body, const RigidState& s, const Wrench& w,
                               const Vec3& gravity);

// Time derivative of the packed state for given accelerations (ẋ = v, q̇, v̇, ω̇).
OdeVec state_derivative(const RigidState& s, const Acceleration& a);

// Conserved quantities of torque-free motion: kinetic energy ½ m v² + ½ ωᵀ I ω (J) and the
// angular momentum about the CoG I ω (internal frame, kg·m²/s).
double kinetic_energy(const BodyProperties& body, const RigidState& s);
Vec3 angular_momentum(const BodyProperties& body, const RigidState& s);

// Heel angle in the thesis' sense (positive = heeling toward the water, i.e. the negative rotation
// about the internal x axis): the angle of the body's transverse (y) axis in the yz-plane.
double thesis_heel(const Quat& q);

}  // namespace sl::motion
