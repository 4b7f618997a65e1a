// Aerodynamic wrench, thesis 2.4 (2.53)–(2.62), generalised to any hull: along each body axis e_i
// (ξ = body y, ζ = body z of the thesis, plus the length x), B_i = ½ c_D ρ_a A_i V_i |V_i| e_i with
// A_i the shadow of the DRY part of the hull (above the flat water level) on the plane normal to
// e_i and V_i the relative wind (2.54)–(2.57) along e_i; applied at the centre of that shadow.
#pragma once
#include "geometry/hull.hpp"
#include "geometry/rigid.hpp"
#include <array>

namespace sl::motion {

struct WindParams {
  double speed = 0.0;          // V_B, m/s
  double gamma_a = 1.5707963267948966;  // angle with the lengthwise (x) axis in the xy-plane, rad
  double gamma_b = 0.0;        // inclination with the horizontal plane, rad (> 0: blowing upward)
  double c_D = 1.0;            // drag coefficient (thesis 4.5 uses 1)
  double rho_air = 1.225;      // kg/m³
  bool on_quay = false;        // also act in phases 1 and 2 (thesis 5.4 A); thesis: phase 3 only
};

// Wind velocity in the internal frame: V_B (cos γ_a, sin γ_a cos γ_b, sin γ_a sin γ_b)
// (thesis (2.54)–(2.55) with z up).
Vec3 wind_velocity(const WindParams& w);

struct WindLoad {
  Wrench wrench;                      // about the CoG
  Vec3 area = Vec3::Zero();           // A_i along body axes x, y (ξ), z (ζ), m²
  Vec3 v_rel = Vec3::Zero();          // relative wind along the body axes, m/s
  std::array<Vec3, 3> centre{};       // centres of pressure (internal frame)
};

// The wind load on the hull at state s with the water at z = z_water.
WindLoad wind_load(const geo::Hull& hull, const RigidState& s, double z_water, const WindParams& w);

}  // namespace sl::motion
