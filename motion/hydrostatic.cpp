// Buoyancy and its moment from the exactly clipped submerged hull; optional linear damping.
#include "motion/hydrostatic.hpp"

namespace sl::motion {

Wrench HydrostaticWrench::operator()(const RigidState& s) const {
  Wrench w;
  const geo::HullCut c = submerged(s);
  if (c.volume > 0.0) {
    w.force = Vec3(0.0, 0.0, p_.rho * p_.gravity * c.volume);
    w.torque = (c.centroid - s.x).cross(w.force);
  }
  if (!p_.damping.isZero()) {
    const Vec6 d = -p_.damping * velocity6(s);
    w.force += d.head<3>();
    w.torque += d.tail<3>();
  }
  return w;
}

}  // namespace sl::motion
