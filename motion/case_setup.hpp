// Launch parameters from the geometric data of thesis Appendix A (Figures A.1–A.2, Table A.1–A.2):
// the slipway slope α = atan(h_lk / b_lk) of the left slope, the still-water level h_w − h_lc in
// the canal frame (z = 0 at the top of the left quay's edge), the CoG offsets KG, JG of the hull.
#pragma once
#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"
#include "motion/launch.hpp"
#include <cmath>

namespace sl::motion {

struct VesselMass {
  double mass = 47.8;  // kg (case 2a)
  double i_x = 0.170;  // m, radius of gyration about x (Appendix A)
  double i_y = -1.0;   // m; <= 0: that of a homogeneous box sqrt((l² + h²)/12)
  double i_z = -1.0;   // m; <= 0: sqrt((l² + b²)/12)
};

inline LaunchParams make_launch_params(const geo::BoxHullParams& hull, const geo::CanalParams& canal,
                                       const VesselMass& vm, const SleighParams& sleigh, double V,
                                       double beta = 0.0, double y0 = 0.0) {
  LaunchParams p;
  const double iy = vm.i_y > 0 ? vm.i_y : std::sqrt((hull.l_v * hull.l_v + hull.h_v * hull.h_v) / 12.0);
  const double iz = vm.i_z > 0 ? vm.i_z : std::sqrt((hull.l_v * hull.l_v + hull.b_v * hull.b_v) / 12.0);
  p.body = BodyProperties::from_gyration(vm.mass, vm.i_x, iy, iz);
  p.KG = hull.KG;
  p.JG = hull.JG;
  p.sleigh = sleigh;
  p.alpha = canal.b_lk > 0.0 ? std::atan(canal.h_lk / canal.b_lk) : 0.0;
  p.edge = QuayEdge{0.0, 0.0};
  p.z_water = canal.h_w - canal.h_lc;
  p.V = V;
  p.beta = beta;
  p.y0 = y0;
  return p;
}

}  // namespace sl::motion
