// The discrete pressure operator of (3.18), D_h^F G_h, in the symmetric positive (semi-)definite
// form used by every solver:
//   (A p)_c = Σ_faces c_f (p_c − p_nb) + d_c p_c      for every unknown cell c,
// with face coefficients c_f = A_f · S_f / Δ_f (edge aperture × face area / centre distance),
// zero toward walls, closed faces and cells that are not unknowns (Neumann), and d_c the
// ghost-fluid Dirichlet coefficient of an S cell (Gibou et al. 2002; the symmetric form of
// (3.14)): the face toward an empty neighbour contributes c_f/θ to d_c and c_f/θ · p0 to the
// right-hand side, θ the fraction of the centre distance that lies in the water.
// Cells that are not unknowns (E, X, solid) have active = 0 and are left untouched by solvers.
#pragma once
#include "solver/comm.hpp"
#include "solver/field.hpp"

namespace sl {

// (A x)_c from raw arrays: face coefficients cx, cy, cz, Dirichlet coefficient dd, storage
// index c and strides sy, sz (x stride 1). The one expression every solver kernel uses, so that
// all of them give bitwise the same A x.
inline double stencil_apply(const double* cx, const double* cy, const double* cz, const double* dd, const double* x,
                            std::ptrdiff_t c, std::ptrdiff_t sy, std::ptrdiff_t sz) {
  const double xc = x[c];
  return cx[c - 1] * (xc - x[c - 1]) + cx[c] * (xc - x[c + 1]) + cy[c - sy] * (xc - x[c - sy]) + cy[c] * (xc - x[c + sy]) +
         cz[c - sz] * (xc - x[c - sz]) + cz[c] * (xc - x[c + sz]) + dd[c] * xc;
}

struct PoissonOperator {
  const Grid* grid = nullptr;
  const Comm* comm = nullptr;
  Field cx, cy, cz;      // cx(i,j,k): coupling of cells (i,j,k) and (i+1,j,k); cy, cz likewise (m)
  Field dirichlet;       // d_c (m); 0 where the cell has no Dirichlet face
  LabelField active;     // 1: unknown; 0: not part of the system

  PoissonOperator() = default;
  PoissonOperator(const Grid& g, const Comm& c);

  // Diagonal of A at cell (i,j,k).
  double diag(int i, int j, int k) const {
    return cx(i - 1, j, k) + cx(i, j, k) + cy(i, j - 1, k) + cy(i, j, k) + cz(i, j, k - 1) + cz(i, j, k) +
           dirichlet(i, j, k);
  }
  // y = A x on active cells (y = 0 elsewhere). x's ghosts are refreshed through the comm first.
  void apply(Field& x, Field& y) const;
  // r = b − A x on active cells; returns ‖r‖₂ over active cells.
  double residual(Field& x, const Field& b, Field& r) const;
  // True when no Dirichlet coefficient is present: A is singular (constants in its null space)
  // and b must be made compatible (Σ b = 0 over each connected component).
  bool singular() const;
  // Zero every coefficient that touches an inactive cell or the domain edge of a non-periodic
  // direction; call after filling cx, cy, cz, dirichlet and active.
  void finalize();
  // Number of unknowns.
  std::size_t unknowns() const;
  // Inner product over active cells (deterministic, slab-ordered).
  double dot(const Field& a, const Field& b) const;
};

}  // namespace sl
