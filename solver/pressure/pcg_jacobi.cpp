// Jacobi-preconditioned conjugate gradients over the matrix-free operator: the simplest
// correct baseline solver (and a check on the others).
#include "solver/pressure/pcg_jacobi.hpp"

#include <cmath>

namespace sl {

SolveStats PcgJacobi::solve(const PoissonOperator& A, const Field& b_in, Field& p, const SolverOptions& opt) {
  const Grid& g = *A.grid;
  Field b_storage;
  const Field& b = compatible_rhs(A, b_in, b_storage);
  Field r(g, Where::Cell, "r"), z(g, Where::Cell, "z"), d(g, Where::Cell, "d"), q(g, Where::Cell, "q");
  const double bnorm = std::sqrt(A.dot(b, b));
  SolveStats st;
  if (bnorm == 0.0) {
    p.fill(0.0);
    st.converged = true;
    return st;
  }
  double rnorm = A.residual(p, b, r);
  const std::size_t n = g.size();
  auto precondition = [&](const Field& rr, Field& zz) {
#pragma omp parallel for collapse(2)
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          const double dg = A.diag(i, j, k);
          zz(i, j, k) = (A.active(i, j, k) && dg > 0) ? rr(i, j, k) / dg : 0.0;
        }
  };
  precondition(r, z);
  d = z;
  double rz = A.dot(r, z);
  int it = 0;
  while (rnorm / bnorm > opt.rel_tol && it < opt.max_iterations) {
    A.apply(d, q);
    const double alpha = rz / A.dot(d, q);
#pragma omp parallel for
    for (std::size_t c = 0; c < n; ++c) {
      p[c] += alpha * d[c];
      r[c] -= alpha * q[c];
    }
    precondition(r, z);
    const double rz_new = A.dot(r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for
    for (std::size_t c = 0; c < n; ++c) d[c] = z[c] + beta * d[c];
    rnorm = std::sqrt(A.dot(r, r));
    ++it;
  }
  // report the true residual
  rnorm = A.residual(p, b, r);
  st.iterations = it;
  st.residual = rnorm / bnorm;
  st.converged = st.residual <= opt.rel_tol * 10;
  return st;
}

}  // namespace sl
