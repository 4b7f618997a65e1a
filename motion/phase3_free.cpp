// Phase 3 free motion: thesis (2.28)–(2.33) generalised to quaternions and the full inertia tensor
// with the gyroscopic term ω × Iω (Euler's equations in the internal frame).
#include "motion/phase3_free.hpp"
#include <cmath>

namespace sl::motion {

OdeVec pack_state(const RigidState& s) {
  OdeVec y(kStateSize);
  y.segment<3>(0) = s.x;
  y[3] = s.q.w();
  y[4] = s.q.x();
  y[5] = s.q.y();
  y[6] = s.q.z();
  y.segment<3>(7) = s.v;
  y.segment<3>(10) = s.omega;
  return y;
}

RigidState unpack_state(const OdeVec& y) {
  RigidState s;
  s.x = y.segment<3>(0);
  s.q = Quat(y[3], y[4], y[5], y[6]);
  const double n = s.q.norm();
  if (n > 0.0) s.q.coeffs() /= n;
  s.v = y.segment<3>(7);
  s.omega = y.segment<3>(10);
  return s;
}

void normalise_quaternion(OdeVec& y) {
  const double n = y.segment<4>(3).norm();
  if (n > 0.0) y.segment<4>(3) /= n;
}

OdeVec default_state_weights() {
  OdeVec w = OdeVec::Ones(kStateSize);
  w.segment<4>(3).setConstant(2.0);  // |δq| ≈ |δθ|/2
  return w;
}

Quat quaternion_rate(const Quat& q, const Vec3& omega) {
  const Quat w(0.0, omega.x(), omega.y(), omega.z());
  Quat r = w * q;
  r.coeffs() *= 0.5;
  return r;
}

Acceleration free_acceleration(const BodyProperties& body, const RigidState& s, const Wrench& w,
                               const Vec3& gravity) {
  Acceleration a;
  a.v_dot = w.force / body.mass + gravity;
  const Mat3 iw = body.inertia_world(s.q);
  a.omega_dot = iw.ldlt().solve(w.torque - s.omega.cross(iw * s.omega));
  return a;
}

OdeVec state_derivative(const RigidState& s, const Acceleration& a) {
  OdeVec d(kStateSize);
  d.segment<3>(0) = s.v;
  const Quat qd = quaternion_rate(s.q, s.omega);
  d[3] = qd.w();
  d[4] = qd.x();
  d[5] = qd.y();
  d[6] = qd.z();
  d.segment<3>(7) = a.v_dot;
  d.segment<3>(10) = a.omega_dot;
  return d;
}

double kinetic_energy(const BodyProperties& body, const RigidState& s) {
  return 0.5 * body.mass * s.v.squaredNorm() +
         0.5 * s.omega.dot(body.inertia_world(s.q) * s.omega);
}

Vec3 angular_momentum(const BodyProperties& body, const RigidState& s) {
  return body.inertia_world(s.q) * s.omega;
}

double thesis_heel(const Quat& q) {
  const Vec3 ey = q.toRotationMatrix().col(1);
  return -std::atan2(ey.z(), ey.y());
}

}  // namespace sl::motion
