// Fluid–body coupling of the velocities (thesis 3.1.2, eq. (3.5)–(3.7)): the relaxed iteration
// V_{k+1} = (1−ω) V_k + ω (Vⁿ + δt a(V_k)) with ω halving when it does not converge, Aitken Δ²
// (Irons–Tuck) dynamic relaxation, and a quasi-simultaneous variant (Seubers & Veldman) that moves
// an added-mass estimate M̃ to the left-hand side: (M + M̃)(V_{k+1} − Vⁿ) = δt W(V_k) + M̃ (V_k − Vⁿ).
#pragma once
#include "motion/body.hpp"
#include <functional>
#include <vector>

namespace sl::motion {

enum class CouplingMethod {
  relaxed,             // (3.7) with ω halving (the thesis)
  aitken,              // (3.7) with Aitken Δ² dynamic relaxation
  quasi_simultaneous   // added-mass estimate on the left-hand side, Aitken on the remainder
};

struct CouplingOptions {
  CouplingMethod method = CouplingMethod::aitken;
  double tol = 1e-10;        // stop when |V_{k+1} − V_k| <= tol (|V_{k+1}| + v_floor)
  double v_floor = 1e-3;     // m/s (or rad/s), guards the relative test near rest
  int max_iter = 200;
  double omega0 = 1.0;       // initial relaxation factor
  double omega_min = 1e-6;   // ω halving stops here
  // quasi-simultaneous
  Mat6 added_mass = Mat6::Zero();  // estimate M̃ (kg, kg·m, kg·m²), internal frame
  bool fit_scale = true;     // rescale M̃ by the secant fit ΔW δt ≈ −s M̃ ΔV after each evaluation
  double initial_scale = 1.0;  // s at the first iteration (Launch carries the last fit over steps)
  bool aitken_remainder = true;
  // Instead of Aitken: a least-squares multi-secant correction of the estimate from all pairs
  // (ΔV_j, ΔW_j) of this step (IQN-ILS-like; exact on their span for a linear fluid response).
  bool multi_secant = false;
};

struct CouplingReport {
  int iterations = 0;         // velocity updates = fluid-wrench evaluations of this step
  bool converged = false;
  double omega = 1.0;         // last relaxation factor
  int halvings = 0;
  double scale = 1.0;         // fitted added-mass scale (quasi-simultaneous)
  std::vector<double> changes;  // |V_{k+1} − V_k| per iteration
};

// Generic fixed-point iteration V = G(V) with relaxation (relaxed: ω halving; aitken: Δ²).
// V holds the initial guess on entry and the converged velocity on exit.
CouplingReport iterate_fixed_point(const std::function<Vec6(const Vec6&)>& G, Vec6& V,
                                   const CouplingOptions& o);

// Newton-like iteration of the fixed point V = G(V) with an estimate J of ∂G/∂V: V_{k+1} = V_k +
// A_k⁻¹ (G(V_k) − V_k), A_0 = I − J. quasi_simultaneous: A_k by Broyden's rank-one secant update
// from the last pair of iterates (Broyden 1965, the "good" update; the fluid's wrench is affine in
// the pose offset, so the model becomes exact along each direction the iteration has moved in and
// a linear G converges in at most one update per independent direction, confirmed by the next
// evaluation); aitken (J = 0): A_k = A_0/ω_k, ω_k by Aitken Δ² on the residuals. When
// `refresh` is given and the iteration has not converged after refresh_after evaluations, J is
// re-estimated at the current V (refresh returns it) and the relaxation restarts. 6: with the
// secant update a step that needs 5 or 6 evaluations still converges by itself, and an estimate
// costs one solve per mode (2a, 2D: 3.65 -> 3.21 solves per step, the path unchanged to 1 mm).
CouplingReport iterate_preconditioned(const std::function<Vec6(const Vec6&)>& G, Vec6& V, const Mat6& J,
                                      const CouplingOptions& o, const std::function<Mat6()>& refresh = {},
                                      int refresh_after = 6);

// The body's velocity equation δt⁻¹ M (V − Vⁿ) = W_fluid(V) + W_body(V), solved by the method in o.
// W_fluid is the expensive (re-evaluated) part, W_body the cheap rest (gravity, gyroscopic, wind).
CouplingReport couple_velocity(const Mat6& M, const Vec6& V_n, double dt,
                               const std::function<Vec6(const Vec6&)>& W_fluid,
                               const std::function<Vec6(const Vec6&)>& W_body, Vec6& V,
                               const CouplingOptions& o);

}  // namespace sl::motion
