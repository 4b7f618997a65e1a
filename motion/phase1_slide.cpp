// Phase 1 slide on the slipway: normal force of thesis 2.2 and the slide equation along the slope
// (the 2D reduction of (2.23)–(2.24) with the slope constraint).
#include "motion/phase1_slide.hpp"
#include <cmath>

namespace sl::motion {

SlideSolution solve_slide(double alpha, double m, double gravity, const PlanarLoads& R, double mu,
                          bool constant_velocity) {
  SlideSolution s;
  const double P = m * gravity;
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  s.N = P * ca + R.R_z * ca - R.R_y * sa;
  s.W = mu * s.N;
  if (!constant_velocity) s.s_ddot = (P * sa + R.R_y * ca + R.R_z * sa - s.W) / m;
  return s;
}

}  // namespace sl::motion
