// Generators of pressure-equation test problems (3.18) shared by tests and benchmarks/poisson:
// random cut-cell operators and a tank with a free surface (ghost-fluid Dirichlet, (3.14) in
// symmetric form) and a box hull cut into it (apertures from the exact clipped face areas).
#pragma once
#include "solver/pressure/poisson_operator.hpp"

#include <memory>

namespace sl::ptest {

// Owns grid, communicator, operator and right-hand side (not movable: fields point at grid).
struct PoissonProblem {
  Grid grid;
  Comm comm;
  PoissonOperator op;
  Field rhs;
  explicit PoissonProblem(Grid g)
      : grid(std::move(g)), comm(grid), op(grid, comm), rhs(grid, Where::Cell, "rhs") {}
  PoissonProblem(const PoissonProblem&) = delete;
  PoissonProblem& operator=(const PoissonProblem&) = delete;
};

struct RandomOptions {
  int nx = 8, ny = 8, nz = 8;
  double hx = 1.0, hy = 1.0, hz = 1.0;  // cell sizes (anisotropic if different)
  double inactive_fraction = 0.1;       // cells removed at random (E / X cells)
  double dirichlet_fraction = 0.05;     // active cells given a ghost-fluid Dirichlet coefficient
  bool ensure_dirichlet = true;         // give every connected component a Dirichlet cell (A SPD)
  unsigned seed = 1;
};

// Random apertures in (0,1] on every face, random inactive cells, random Dirichlet set with
// θ in [0.05, 1], random right-hand side in [-1, 1] on active cells.
std::unique_ptr<PoissonProblem> make_random_problem(const RandomOptions& o);

// Tank nx × ny × nz with cells hx × hy × hz; free surface at 60 % of the height: cells whose
// centre lies above it are E (inactive), the S cells below get d = A_z c_z / θ for p = 0 at the
// exact height. A box hull (x in [0.23, 0.77] Lx, y in [0.31, 0.58] Ly, z from 0.37 Lz up
// through the surface) is cut in: cells with open volume fraction < 1/2 are inactive, faces get
// the open fraction of their area. Random rhs in [-1, 1] (seeded) on active cells.
std::unique_ptr<PoissonProblem> make_tank_problem(int nx, int ny, int nz, double hx, double hy, double hz, unsigned seed = 7);

// Connected components of the active cells (6-neighbour coupling through non-zero
// coefficients); comp(i,j,k) = component index or -1. Returns the number of components.
int label_components(const PoissonOperator& A, std::vector<int>& comp);

}  // namespace sl::ptest
