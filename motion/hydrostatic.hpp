// Hydrostatic wrench provider: buoyancy ρ g ∇ and its moment about the CoG from the exactly
// clipped submerged part of the hull below a flat water level (Archimedes; thesis 4.1 draft test),
// plus an optional linear damping −s D (v, ω) on the wetted hull, s = min(1, ∇/∇_ref) growing
// with the submerged volume ∇ (zero for a dry hull). A stand-in for the fluid's (2.46)–(2.47).
#pragma once
#include "geometry/hull.hpp"
#include "geometry/rigid.hpp"
#include "motion/body.hpp"

namespace sl::motion {

struct HydrostaticParams {
  double rho = 999.63;      // kg/m³ (thesis 4.1)
  double gravity = 9.81;    // m/s²
  double z_water = 0.0;     // level of the flat free surface, internal frame, m
  Mat6 damping = Mat6::Zero();  // linear damping on (v, ω): N·s/m, N·m·s
  // Submerged volume at which the damping acts in full (m³; the floating displacement m/ρ is
  // the natural choice). 0: in full as soon as any part of the hull is wet.
  double damping_volume = 0.0;
};

class HydrostaticWrench {
 public:
  HydrostaticWrench(const geo::Hull& hull, const HydrostaticParams& p) : hull_(&hull), p_(p) {}
  Wrench operator()(const RigidState& s) const;
  // Submerged volume (m³) and centre of buoyancy at a pose.
  geo::HullCut submerged(const RigidState& s) const { return hull_->cut_at(s.x, s.q, p_.z_water, true); }
  const HydrostaticParams& params() const { return p_; }

 private:
  const geo::Hull* hull_;
  HydrostaticParams p_;
};

}  // namespace sl::motion
