// Added mass and damping from a forced harmonic motion (the forced-oscillation test): the force
// F(t) on a hull moved by ξ = A sin(ωt + φ) fitted as F ≈ F₀ + a cos(ωt + φ) + b sin(ωt + φ) over
// whole periods after the transient. For a linear system F = −m_a ξ̈ − b_v ξ̇ − c ξ + F₀, so
// b = A (m_a ω² − c) and a = −b_v A ω: m_a = (b/A + c)/ω², b_v = −a/(A ω).
#pragma once
#include <vector>

namespace sl::motion {

struct HarmonicFit {
  double in_phase = 0.0;            // b: the coefficient of sin(ωt + φ), in phase with ξ (N, or N m for a rotation)
  double quadrature = 0.0;          // a: the coefficient of cos(ωt + φ), in phase with ξ̇
  double mean = 0.0;                // F₀
  double added_mass = 0.0;          // m_a = (b/A + c)/ω² (kg, or kg m² for a rotation)
  double damping = 0.0;             // b_v = −a/(A ω) (N s/m, or N m s)
  int periods = 0;                  // whole periods in the window
  double t_from = 0.0, t_to = 0.0;  // the window, t_to = t_from + periods T (s)
  double rms_residual = 0.0;        // √(∫ (F − fit)² dt / (t_to − t_from)) over the window
};

// Fit F(t) sampled at t (strictly increasing, any spacing) for the motion ξ = amplitude
// sin(2π t/period + phase) with the hydrostatic restoring coefficient `restoring` (c: N/m, or N m
// for a rotation), over the window that starts at max(skip_periods T, t.front()) and holds the
// largest whole number of periods up to t.back().
//
// Weighted least squares with the weights of the trapezoidal rule over exactly that window (each
// sample's share of ∫ over the window of the piecewise-linear interpolant; a sample just outside
// takes the part of its interval inside): the normal equations approximate the continuous ones,
// in which 1, cos and sin are orthogonal over whole periods, so the result is the first Fourier
// harmonic of F, the quantity added mass and damping are defined by. Plain least squares over
// the samples would weight the densely sampled parts of a period more (the adaptive time step
// shortens around a slam), and a second harmonic of the force would then leak into a and b.
//
// Throws std::invalid_argument if less than one whole period remains after the skip, if the
// inputs are inconsistent (sizes, t not increasing, non-finite values, amplitude 0, period ≤ 0,
// skip < 0) or if the window holds too few samples to determine F₀, a and b.
HarmonicFit fit_harmonic(const std::vector<double>& t, const std::vector<double>& F, double amplitude, double period,
                         double phase, double restoring, double skip_periods);

}  // namespace sl::motion
