// Rigid-body properties of the launched vessel: mass, inertia tensor about the CoG from the radii
// of gyration (thesis 4.6: I = i² m), and the 6x6 generalised mass used by the coupling (3.7).
// Thesis chapter 2.1 (2.1–2.6); Appendix A (case 2a data).
#pragma once
#include "geometry/rigid.hpp"
#include "geometry/vec.hpp"

namespace sl::motion {

struct BodyProperties {
  double mass = 1.0;                      // kg
  Mat3 inertia_body = Mat3::Identity();   // kg·m², about the CoG, body axes

  // I = diag(i_x², i_y², i_z²) m (principal axes = body axes).
  static BodyProperties from_gyration(double m, double i_x, double i_y, double i_z) {
    BodyProperties b;
    b.mass = m;
    b.inertia_body = Vec3(i_x * i_x * m, i_y * i_y * m, i_z * i_z * m).asDiagonal();
    return b;
  }
  // Inertia tensor in the internal frame for orientation q: R I Rᵀ.
  Mat3 inertia_world(const Quat& q) const {
    const Mat3 r = q.toRotationMatrix();
    return r * inertia_body * r.transpose();
  }
  // diag(m, m, m, I_world): the generalised mass for (v, ω).
  Mat6 generalised_mass(const Quat& q) const {
    Mat6 m6 = Mat6::Zero();
    m6.topLeftCorner<3, 3>() = mass * Mat3::Identity();
    m6.bottomRightCorner<3, 3>() = inertia_world(q);
    return m6;
  }
};

// Generalised velocity (v, ω) and wrench (F, M) as 6-vectors.
inline Vec6 velocity6(const RigidState& s) {
  Vec6 v;
  v << s.v, s.omega;
  return v;
}
inline void set_velocity6(RigidState& s, const Vec6& v) {
  s.v = v.head<3>();
  s.omega = v.tail<3>();
}
inline Vec6 wrench6(const Wrench& w) {
  Vec6 v;
  v << w.force, w.torque;
  return v;
}
inline Wrench wrench_from6(const Vec6& v) {
  Wrench w;
  w.force = v.head<3>();
  w.torque = v.tail<3>();
  return w;
}

}  // namespace sl::motion
