// Phase 1: the sleigh slides down the slipway of slope α (thesis 2.1–2.2, (2.23)–(2.24)) with the
// normal force N = P cos α + R_z cos α − R_y sin α (thesis frame, z down). Either the thesis'
// constant velocity V, or (thesis 5.4 A) the velocity determined by the forces along the slope with
// friction W = μ N opposing the slide: m s̈ = P sin α + R_y cos α + R_z sin α − μ N.
#pragma once
#include "motion/thesis_frame.hpp"

namespace sl::motion {

struct SlideSolution {
  double N = 0.0;      // N
  double W = 0.0;      // N
  double s_ddot = 0.0; // acceleration along the slope toward the water, m/s² (0 if constant V)
};

SlideSolution solve_slide(double alpha, double m, double gravity, const PlanarLoads& R, double mu,
                          bool constant_velocity);

}  // namespace sl::motion
