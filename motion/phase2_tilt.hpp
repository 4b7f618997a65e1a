// Phase 2: tilting about the quay edge (thesis 2.1–2.2): equations (2.25)–(2.27), the contact
// constraint (2.38), its second derivative (2.39)–(2.42) and the normal force (2.43); W = μ_M N.
// Thesis frame (z down). The signs of the [h_cg + h_s⁰] cos ω terms of (2.40) and (2.41) are taken
// from differentiating (2.38) (the printed ones are opposite; see `literal_thesis_signs`).
#pragma once
#include "motion/thesis_frame.hpp"

namespace sl::motion {

struct TiltGeometry {
  double alpha = 0.0;  // slope angle of the slipway (rad, descending toward the water)
  double beta = 0.0;   // initial heel of the vessel on the sleigh (rad); ω = α − β
  double H = 0.0;      // h_cg + h_s⁰: CoG height above the sleigh bottom along the vessel axis (m)
  double mu_M = 0.0;   // friction coefficient while tilting
};

struct TiltSolution {
  double kappa = 0, a = 0, b = 0, d = 0, e = 0, f = 0;  // (2.21), (2.22), (2.40)–(2.42)
  double N = 0;      // normal force (2.43), N
  double W = 0;      // friction μ_M N, N
  double ydd = 0, zdd = 0, phidd = 0;  // (2.25)–(2.27)
};

// N and the accelerations for the planar state p under loads R (hydro + wind, thesis frame),
// gravity P = m g. If literal_thesis_signs, (2.40)–(2.41) are used exactly as printed.
TiltSolution solve_tilt(const TiltGeometry& g, double m, double I_x, double gravity,
                        const PlanarState& p, const PlanarLoads& R,
                        bool literal_thesis_signs = false);

// (2.38): z_G − (y_G tan κ − H cos ω / cos κ), m; and its time derivative, m/s.
double tilt_constraint(const TiltGeometry& g, const PlanarState& p);
double tilt_constraint_rate(const TiltGeometry& g, const PlanarState& p);

// Project p onto the constraint: z from (2.38), ż from its derivative (y, φ and their rates kept).
void project_tilt(const TiltGeometry& g, PlanarState& p);

// χ of (2.34): distance from the edge O to G' along the sleigh bottom (m), from (2.36).
double tilt_chi(const TiltGeometry& g, const PlanarState& p);

}  // namespace sl::motion
