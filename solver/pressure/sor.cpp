// Red-black SOR for (3.18)-(3.19) (thesis 3.2.3) with the relaxation factor adjusted from the
// measured convergence rate (Young's relation, see sor.hpp). Colours from the global index
// parity, so results do not depend on the thread count.
#include "solver/pressure/sor.hpp"

#include <algorithm>
#include <cmath>

namespace sl {

void sor_sweep(const PoissonOperator& A, const Field& b, Field& p, double omega, bool forward) {
  const Grid& g = *A.grid;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(g.stride(1)), sz = static_cast<std::ptrdiff_t>(g.stride(2));
  const double *CX = A.cx.data(), *CY = A.cy.data(), *CZ = A.cz.data(), *D = A.dirichlet.data(), *B = b.data();
  const std::uint8_t* act = A.active.data();
  double* P = p.data();
  const int x0 = A.comm->x_offset();  // colours by the global index parity
  for (int pass = 0; pass < 2; ++pass) {
    const int colour = forward ? pass : 1 - pass;
    A.comm->exchange_ghosts(p);
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(g.idx(0, j, k));
        const int i0 = (colour + j + k + x0) & 1;
        for (int i = i0; i < nx; i += 2) {
          const std::ptrdiff_t c = row + i;
          if (!act[c]) continue;
          const double dg = CX[c - 1] + CX[c] + CY[c - sy] + CY[c] + CZ[c - sz] + CZ[c] + D[c];
          if (dg <= 0.0) continue;
          const double s = B[c] + CX[c - 1] * P[c - 1] + CX[c] * P[c + 1] + CY[c - sy] * P[c - sy] + CY[c] * P[c + sy] +
                           CZ[c - sz] * P[c - sz] + CZ[c] * P[c + sz];
          P[c] = (1.0 - omega) * P[c] + omega * s / dg;
        }
      }
  }
}

SolveStats RedBlackSor::solve(const PoissonOperator& A, const Field& b_in, Field& p, const SolverOptions& opt) {
  const Grid& g = *A.grid;
  Field b_storage;
  const Field& b = compatible_rhs(A, b_in, b_storage);
  Field r(g, Where::Cell, "r");
  SolveStats st;
  const double bnorm = std::sqrt(A.dot(b, b));
  if (bnorm == 0.0) {
    p.fill(0.0);
    st.converged = true;
    return st;
  }
  double rnorm = A.residual(p, b, r);
  // A periodic direction of an odd number of cells puts two neighbours across the wrap in the
  // same colour: the ordering is not consistent, Young's relation does not hold, and the adjusted
  // ω diverged (residual 1e47 on 13 periodic x cells). There ω stays 1 (red-black Gauss–Seidel,
  // the same-colour pair updated as in Jacobi), which converges for this operator.
  const int counts[3] = {A.comm->nx_global(), g.ny(), g.nz()};
  const bool periodic[3] = {A.comm->x_periodic(), g.y().periodic(), g.z().periodic()};
  bool consistent = true;
  for (int d = 0; d < 3; ++d) consistent = consistent && !(periodic[d] && counts[d] % 2 == 1);
  if (!consistent) omega_ = 1.0;
  double r_mark = rnorm;  // residual when ω was last changed
  int it = 0, it_mark = 0;
  const int m = std::max(1, check_every);
  while (rnorm / bnorm > opt.rel_tol && it < opt.max_iterations) {
    const int n = std::min(m, opt.max_iterations - it);
    for (int s = 0; s < n; ++s) sor_sweep(A, b, p, omega_);
    it += n;
    rnorm = A.residual(p, b, r);
    // Young: for ω below the optimum the asymptotic rate λ obeys (λ+ω−1)² = λω²μ², μ the
    // Jacobi spectral radius. The rate, measured as the mean over all sweeps since ω last
    // changed (the residual of SOR oscillates), approaches λ from below, so the estimate of μ
    // (and of ω_opt) grows toward the true value: only increase ω. Beyond the optimum
    // λ = ω − 1 (complex pair), where the relation is a fixed point that noise would ratchet
    // upward: re-estimate only while λ is clearly above ω − 1.
    const int span = it - it_mark;
    if (consistent && span >= 2 * m && rnorm > 0.0 && r_mark > 0.0) {
      const double rate = std::pow(rnorm / r_mark, 1.0 / span);
      if (rate < 1.0 && rate > (omega_ - 1.0) + 0.3 * (2.0 - omega_)) {
        const double mu2 = std::clamp((rate + omega_ - 1.0) * (rate + omega_ - 1.0) / (rate * omega_ * omega_), 0.0, 1.0 - 1e-12);
        const double w = std::min(2.0 / (1.0 + std::sqrt(1.0 - mu2)), 1.99);
        if (w > omega_ + 1e-3) {
          omega_ = w;
          r_mark = rnorm;
          it_mark = it;
        }
      }
    }
  }
  st.iterations = it;
  st.residual = rnorm / bnorm;
  st.converged = st.residual <= opt.rel_tol;
  return st;
}

}  // namespace sl
