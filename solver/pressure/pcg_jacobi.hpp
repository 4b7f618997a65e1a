// Jacobi-preconditioned CG: the simplest correct pressure solver, a baseline for the others.
#pragma once
#include "solver/pressure/pressure_solver.hpp"

namespace sl {
class PcgJacobi final : public PressureSolver {
 public:
  std::string name() const override { return "pcg-jacobi"; }
  void setup(const PoissonOperator&) override {}
  SolveStats solve(const PoissonOperator& A, const Field& b, Field& p, const SolverOptions& opt) override;
};
}  // namespace sl
