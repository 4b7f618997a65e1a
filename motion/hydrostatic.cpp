// Buoyancy and its moment from the exactly clipped submerged hull; optional linear damping of
// the wetted hull.
#include "motion/hydrostatic.hpp"

#include <algorithm>

namespace sl::motion {

Wrench HydrostaticWrench::operator()(const RigidState& s) const {
  Wrench w;
  const geo::HullCut c = submerged(s);
  if (c.volume > 0.0) {
    w.force = Vec3(0.0, 0.0, p_.rho * p_.gravity * c.volume);
    w.torque = (c.centroid - s.x).cross(w.force);
  }
  if (!p_.damping.isZero() && c.volume > 0.0) {
    // Damping is the water's: none on a dry hull, growing with the wetted part up to the
    // floating displacement (a drop-in continuous at water entry).
    const double scale = p_.damping_volume > 0.0 ? std::min(1.0, c.volume / p_.damping_volume) : 1.0;
    const Vec6 d = -scale * (p_.damping * velocity6(s));
    w.force += d.head<3>();
    w.torque += d.tail<3>();
  }
  return w;
}

}  // namespace sl::motion
