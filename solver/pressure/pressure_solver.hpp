// The common interface of the pressure Poisson solvers (red-black SOR, MG-preconditioned CG,
// CHOLMOD, and the simple Jacobi-PCG baseline). Solvers see only the PoissonOperator.
#pragma once
#include "solver/pressure/poisson_operator.hpp"

#include <memory>
#include <string>
#include <vector>

namespace sl {

struct SolveStats {
  int iterations = 0;
  double residual = 0.0;  // final ‖b − A p‖ / ‖b‖ (relative; 0 if b = 0)
  bool converged = false;
};

struct SolverOptions {
  double rel_tol = 1e-10;  // relative residual tolerance
  int max_iterations = 10000;
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual std::string name() const = 0;
  // (Re)build whatever depends on the operator (coarse levels, factorisation). Called whenever
  // the operator's coefficients change (every step in a launch).
  virtual void setup(const PoissonOperator& A) = 0;
  // Solve A p = b on the active cells, p holding the initial guess (warm start). If A is
  // singular (no Dirichlet cells) the solver removes b's mean on the active cells first.
  virtual SolveStats solve(const PoissonOperator& A, const Field& b, Field& p, const SolverOptions& opt) = 0;
  // Fields of the operator's grid whose values the caller does not need between setup() and
  // the end of solve() (their values are overwritten then); a solver that keeps grid-sized work
  // vectors uses them instead of its own storage (the free-surface step lends the velocity
  // fields that its correction recomputes). The pointers must stay valid; empty: no loan.
  virtual void lend_workspace(const std::vector<Field*>& fields) { (void)fields; }
};

// Names: "pcg-jacobi", and whatever solver/pressure/ registers ("sor", "mgpcg", "cholmod").
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name);
std::vector<std::string> pressure_solver_names();

// Remove the mean of b over the active cells (compatibility for singular Neumann problems).
void make_compatible(const PoissonOperator& A, Field& b);
// The right-hand side a solver works on: `b` itself, or, when A is singular, a copy of it in
// `storage` with its mean removed (so a regular system costs no copy of b).
const Field& compatible_rhs(const PoissonOperator& A, const Field& b, Field& storage);

}  // namespace sl
