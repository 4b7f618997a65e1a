// What crosses between the fluid (solver/) and the body (motion/): a wrench about the CoG and
// the rigid-body state (DESIGN.md). Lives in geometry/ because both sides depend on it and
// solver/ and motion/ never include each other.
#pragma once
#include "geometry/vec.hpp"

namespace sl {
struct Wrench {
  Vec3 force = Vec3::Zero();   // N, internal frame
  Vec3 torque = Vec3::Zero();  // N·m, about the CoG, internal frame
  Wrench& operator+=(const Wrench& o) { force += o.force; torque += o.torque; return *this; }
};
inline Wrench operator+(Wrench a, const Wrench& b) { return a += b; }

struct RigidState {
  Vec3 x = Vec3::Zero();          // CoG position, m
  Quat q = Quat::Identity();      // body-to-internal-frame rotation
  Vec3 v = Vec3::Zero();          // CoG velocity, m/s
  Vec3 omega = Vec3::Zero();      // angular velocity, rad/s, internal frame
  // Velocity of the material point at position p (internal frame): v + ω × (p − x).
  Vec3 point_velocity(const Vec3& p) const { return v + omega.cross(p - x); }
};
}  // namespace sl
