// Phase 2 tilting about the quay edge: (2.21)–(2.22), (2.25)–(2.27), (2.38)–(2.43) of the thesis.
// d and e from differentiating (2.38) twice: z̈ = f ÿ + e φ̈ + d.
#include "motion/phase2_tilt.hpp"
#include <cmath>

namespace sl::motion {

TiltSolution solve_tilt(const TiltGeometry& g, double m, double I_x, double gravity,
                        const PlanarState& p, const PlanarLoads& R, bool literal_thesis_signs) {
  TiltSolution s;
  const double omega_w = g.alpha - g.beta;
  const double C = g.H * std::cos(omega_w);
  s.kappa = p.phi + omega_w;
  const double sk = std::sin(s.kappa), ck = std::cos(s.kappa);
  s.a = sk - g.mu_M * ck;                           // (2.21)
  s.b = ck + g.mu_M * sk;                           // (2.22)
  const double sgn = literal_thesis_signs ? 1.0 : -1.0;
  s.d = (2.0 * p.yd * p.phid * ck + 2.0 * p.y * p.phid * p.phid * sk) / (ck * ck * ck) +
        sgn * C * p.phid * p.phid * (1.0 + sk * sk) / (ck * ck * ck);  // (2.40)
  s.e = p.y / (ck * ck) + sgn * C * sk / (ck * ck);                     // (2.41)
  s.f = sk / ck;                                                        // (2.42)
  const double P = m * gravity;
  const double arm = s.a * p.z + s.b * p.y;
  const double me_I = m * s.e / I_x;
  s.N = ((P + R.R_z) - (R.R_y * s.f + R.M_x * me_I + m * s.d)) /
        (s.b + s.a * s.f + arm * me_I);                                 // (2.43)
  s.W = g.mu_M * s.N;
  s.ydd = (s.N * s.a + R.R_y) / m;                                      // (2.25)
  s.zdd = (P - s.N * s.b + R.R_z) / m;                                  // (2.26)
  s.phidd = (s.N * arm + R.M_x) / I_x;                                  // (2.27)
  return s;
}

double tilt_constraint(const TiltGeometry& g, const PlanarState& p) {
  const double omega_w = g.alpha - g.beta;
  const double k = p.phi + omega_w;
  return p.z - (p.y * std::tan(k) - g.H * std::cos(omega_w) / std::cos(k));
}

double tilt_constraint_rate(const TiltGeometry& g, const PlanarState& p) {
  const double omega_w = g.alpha - g.beta;
  const double k = p.phi + omega_w;
  const double ck = std::cos(k), sk = std::sin(k);
  const double zd = p.yd * sk / ck + p.y * p.phid / (ck * ck) -
                    g.H * std::cos(omega_w) * p.phid * sk / (ck * ck);
  return p.zd - zd;
}

void project_tilt(const TiltGeometry& g, PlanarState& p) {
  p.z -= tilt_constraint(g, p);
  p.zd -= tilt_constraint_rate(g, p);
}

double tilt_chi(const TiltGeometry& g, const PlanarState& p) {
  // G = O + χ (cos κ, sin κ) + H (sin φ, −cos φ)  (2.36)
  const double k = p.phi + g.alpha - g.beta;
  const double gy = p.y - g.H * std::sin(p.phi);
  const double gz = p.z + g.H * std::cos(p.phi);
  return gy * std::cos(k) + gz * std::sin(k);
}

}  // namespace sl::motion
