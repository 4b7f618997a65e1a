// Velocity coupling iterations: (3.7) with ω halving, Aitken Δ² (Irons & Tuck 1969; Küttler &
// Wall 2008) and the quasi-simultaneous added-mass variant (Seubers & Veldman, ComFLOW).
#include "motion/coupling.hpp"
#include <Eigen/Dense>
#include <cmath>

namespace sl::motion {
namespace {
bool small_change(const Vec6& dv, const Vec6& v, const CouplingOptions& o) {
  return dv.norm() <= o.tol * (v.norm() + o.v_floor);
}
}  // namespace

CouplingReport iterate_fixed_point(const std::function<Vec6(const Vec6&)>& G, Vec6& V,
                                   const CouplingOptions& o) {
  if (o.method == CouplingMethod::aitken) return iterate_preconditioned(G, V, Mat6::Zero(), o);
  CouplingReport rep;
  double omega = o.omega0;
  const Vec6 V_start = V;
  double last_change = 1e300;
  int growth = 0;
  for (int k = 0; k < o.max_iter; ++k) {
    const Vec6 r = G(V) - V;  // residual of (3.7): G(V_k) − V_k
    ++rep.iterations;
    const Vec6 step = omega * r;
    V += step;
    const double change = step.norm();
    rep.changes.push_back(change);
    if (!std::isfinite(change)) break;
    if (small_change(step, V, o)) {
      rep.converged = true;
      break;
    }
    if (o.method == CouplingMethod::relaxed) {
      // ω halving (thesis 3.1.2): if the change does not decrease, halve ω and restart.
      growth = change >= last_change ? growth + 1 : 0;
      if (growth >= 2 && omega > o.omega_min) {
        omega *= 0.5;
        ++rep.halvings;
        V = V_start;
        growth = 0;
        last_change = 1e300;
        continue;
      }
    }
    last_change = change;
  }
  rep.omega = omega;
  return rep;
}

CouplingReport iterate_preconditioned(const std::function<Vec6(const Vec6&)>& G, Vec6& V, const Mat6& J,
                                      const CouplingOptions& o, const std::function<Mat6()>& refresh,
                                      int refresh_after) {
  CouplingReport rep;
  const bool broyden = o.method == CouplingMethod::quasi_simultaneous;
  Mat6 A = Mat6::Identity() - J;  // model of ∂(V − G(V))/∂V
  Eigen::PartialPivLU<Mat6> lu(A);
  double omega = o.omega0;
  Vec6 r_prev = Vec6::Zero(), F_prev = Vec6::Zero(), V_prev = V;
  bool have_prev = false, refreshed = false;
  for (int k = 0; k < o.max_iter; ++k) {
    if (refresh && !refreshed && k == refresh_after) {
      A = Mat6::Identity() - refresh();  // J at the current iterate
      lu.compute(A);
      refreshed = true;
      have_prev = false;
      omega = o.omega0;
    }
    const Vec6 F = G(V) - V;
    ++rep.iterations;
    Vec6 step;
    if (broyden) {
      if (have_prev) {
        // secant A ΔV = −ΔF (F = G(V) − V decreases along the model's Newton direction)
        const Vec6 dV = V - V_prev;
        const double dd = dV.squaredNorm();
        if (dd > 0.0) {
          const Mat6 A1 = A + (-(F - F_prev) - A * dV) * dV.transpose() / dd;
          const Eigen::PartialPivLU<Mat6> lu1(A1);
          if (std::abs(lu1.determinant()) > 1e-12 * std::abs(lu.determinant())) {
            A = A1;
            lu = lu1;
          }
        }
      }
      step = lu.solve(F);
      F_prev = F;
      V_prev = V;
    } else {
      const Vec6 r = lu.solve(F);
      if (have_prev) {
        const Vec6 dr = r - r_prev;
        const double dd = dr.squaredNorm();
        if (dd > 0.0) omega = -omega * r_prev.dot(dr) / dd;
      }
      step = omega * r;
      r_prev = r;
    }
    V += step;
    const double change = step.norm();
    rep.changes.push_back(change);
    if (!std::isfinite(change)) break;
    if (small_change(step, V, o)) {
      rep.converged = true;
      break;
    }
    have_prev = true;
  }
  rep.omega = omega;
  return rep;
}

CouplingReport couple_velocity(const Mat6& M, const Vec6& V_n, double dt,
                               const std::function<Vec6(const Vec6&)>& W_fluid,
                               const std::function<Vec6(const Vec6&)>& W_body, Vec6& V,
                               const CouplingOptions& o) {
  if (o.method != CouplingMethod::quasi_simultaneous) {
    const Eigen::LDLT<Mat6> Minv(M);
    auto G = [&](const Vec6& v) -> Vec6 {
      return V_n + dt * Minv.solve(W_fluid(v) + W_body(v));
    };
    return iterate_fixed_point(G, V, o);
  }
  // Quasi-simultaneous: V̂ = Vⁿ + (M + s M̃)⁻¹ [δt W(V_k) + s M̃ (V_k − Vⁿ)], then Aitken on the
  // remainder V_{k+1} = V_k + ω_k (V̂ − V_k). After every fluid evaluation the scale s of the
  // estimate is refitted from the secant ΔW δt ≈ −s M̃ ΔV (exact when M_a ∝ M̃). With
  // multi_secant, the fluid Jacobian model J = −s M̃/δt is corrected on the span of all (ΔV, ΔW)
  // pairs, J ← J + (ΔW − J ΔV) ΔV⁺, and V_{k+1} = Vⁿ + (M − δt J)⁻¹ δt [W_k + W_b − J (V_k − Vⁿ)].
  CouplingReport rep;
  double s = o.initial_scale, omega = 1.0;
  Vec6 Wf = W_fluid(V);
  Vec6 V_prev = V, Wf_prev = Wf, r_prev = Vec6::Zero();
  bool have_prev = false;
  std::vector<Vec6> dVs, dWs;
  for (int k = 0; k < o.max_iter; ++k) {
    const Mat6 Mest = s * o.added_mass;
    Vec6 step;
    if (o.multi_secant) {
      Mat6 J = -Mest / dt;
      if (!dVs.empty()) {
        const int m = static_cast<int>(dVs.size());
        Eigen::MatrixXd D(6, m), E(6, m);
        for (int j = 0; j < m; ++j) {
          D.col(j) = dVs[static_cast<std::size_t>(j)];
          E.col(j) = dWs[static_cast<std::size_t>(j)];
        }
        const Eigen::MatrixXd Dp = D.completeOrthogonalDecomposition().pseudoInverse();
        J += (E - J * D) * Dp;
      }
      const Vec6 Vnew = V_n + (M - dt * J).partialPivLu().solve(dt * (Wf + W_body(V) - J * (V - V_n)));
      step = Vnew - V;
    } else {
      const Vec6 Vhat = V_n + (M + Mest).ldlt().solve(dt * (Wf + W_body(V)) + Mest * (V - V_n));
      const Vec6 r = Vhat - V;
      if (o.aitken_remainder && have_prev) {
        const Vec6 dr = r - r_prev;
        const double dd = dr.squaredNorm();
        if (dd > 0.0) omega = -omega * r_prev.dot(dr) / dd;
      }
      step = omega * r;
      r_prev = r;
    }
    V_prev = V;
    V += step;
    ++rep.iterations;
    rep.changes.push_back(step.norm());
    if (!std::isfinite(step.norm())) break;
    if (small_change(step, V, o)) {
      rep.converged = true;
      break;
    }
    Wf_prev = Wf;
    Wf = W_fluid(V);
    have_prev = true;
    if (o.multi_secant && step.norm() > 0.0) {
      dVs.push_back(V - V_prev);
      dWs.push_back(Wf - Wf_prev);
      if (dVs.size() > 6) {
        dVs.erase(dVs.begin());
        dWs.erase(dWs.begin());
      }
    }
    // Refit only from a step well above the convergence tolerance (a real fluid's wrench carries
    // solver noise), and keep the scale within [0.1, 10] of the given estimate.
    if (o.fit_scale && step.norm() > 1e3 * o.tol * (V.norm() + o.v_floor)) {
      const Vec6 mdv = o.added_mass * (V - V_prev);
      const double den = mdv.squaredNorm();
      if (den > 0.0) {
        const double s_new = -dt * (Wf - Wf_prev).dot(mdv) / den;
        if (std::isfinite(s_new) && s_new >= 0.1 * o.initial_scale && s_new <= 10.0 * o.initial_scale && std::abs(s_new - s) > 1e-12 * s) {
          s = s_new;
          omega = 1.0;       // the map changed: restart the Δ² sequence
          have_prev = false;
        }
      }
    }
  }
  rep.omega = omega;
  rep.scale = s;
  return rep;
}

}  // namespace sl::motion
