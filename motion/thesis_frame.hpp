// Conversion between the internal frame (x along the quay edge, y toward the water, z up, origin at
// the left quay's edge) and the thesis' frame of chapter 2 (origin at the quay edge in G's
// yz-plane, z positive DOWN, φ positive heeling toward the water): y_t = y − y_e, z_t = −(z − z_e),
// φ_t = −(rotation about x). Forces: R_y,t = F_y, R_z,t = −F_z, M_x,t = −M_x.
#pragma once
#include "geometry/rigid.hpp"
#include "motion/phase3_free.hpp"

#include <array>

namespace sl::motion {

// The quay edge the sleigh tilts over (internal frame; the thesis' origin O).
struct QuayEdge {
  double y = 0.0;  // m
  double z = 0.0;  // m
};

// Planar (yz) state in the thesis frame.
struct PlanarState {
  double y = 0.0, z = 0.0, phi = 0.0;     // m, m, rad
  double yd = 0.0, zd = 0.0, phid = 0.0;  // m/s, m/s, rad/s
};
// Planar loads in the thesis frame (all external loads except gravity, normal force, friction).
struct PlanarLoads {
  double R_y = 0.0, R_z = 0.0, M_x = 0.0;  // N, N, N·m
};

inline PlanarState to_thesis(const RigidState& s, const QuayEdge& e) {
  PlanarState p;
  p.y = s.x.y() - e.y;
  p.z = -(s.x.z() - e.z);
  p.phi = thesis_heel(s.q);
  p.yd = s.v.y();
  p.zd = -s.v.z();
  p.phid = -s.omega.x();
  return p;
}

// A point's (y, z) in the thesis frame: y from the edge toward the water, z its depth below the
// edge (the chines of the time series and the CSV).
inline std::array<double, 2> to_thesis(const Vec3& p, const QuayEdge& e) { return {p.y() - e.y, e.z - p.z()}; }

inline PlanarLoads to_thesis(const Wrench& w) {
  return {w.force.y(), -w.force.z(), -w.torque.x()};
}

// A planar pose in the thesis frame back to the internal frame, keeping x and the x velocity.
inline RigidState from_thesis(const PlanarState& p, const QuayEdge& e, double x) {
  RigidState s;
  s.x = Vec3(x, p.y + e.y, e.z - p.z);
  s.q = Quat(Eigen::AngleAxisd(-p.phi, Vec3::UnitX()));
  s.v = Vec3(0.0, p.yd, -p.zd);
  s.omega = Vec3(-p.phid, 0.0, 0.0);
  return s;
}

}  // namespace sl::motion
