// Red-black successive over-relaxation for the pressure equation (3.18)-(3.19), thesis 3.2.3,
// with the automatically adjusted relaxation factor (Botta & Ellenbroek): the factor is
// re-estimated from the measured convergence rate through Young's relation for consistently
// ordered matrices, (λ + ω − 1)² = λ ω² μ², ω_opt = 2 / (1 + √(1 − μ²)).
#pragma once
#include "solver/pressure/pressure_solver.hpp"

namespace sl {

// One red-black SOR sweep (colour 0 then colour 1 when `forward`, else 1 then 0) of A p = b
// with factor ω: colours by global index parity (i + j + k) mod 2, OpenMP over each colour.
// Cells with zero diagonal (isolated, no Dirichlet) are left unchanged.
void sor_sweep(const PoissonOperator& A, const Field& b, Field& p, double omega, bool forward = true);

class RedBlackSor final : public PressureSolver {
 public:
  std::string name() const override { return "sor"; }
  // Keeps ω for the same grid (the operator changes little per step); a new grid restarts at ω = 1.
  void setup(const PoissonOperator& A) override {
    if (A.grid != grid_) omega_ = 1.0;
    grid_ = A.grid;
  }
  SolveStats solve(const PoissonOperator& A, const Field& b, Field& p, const SolverOptions& opt) override;
  // Current relaxation factor estimate (kept between solves: the operator changes little per step).
  double omega() const { return omega_; }
  // Sweeps between residual checks / factor re-estimates.
  int check_every = 10;

 private:
  double omega_ = 1.0;
  const Grid* grid_ = nullptr;
};

}  // namespace sl
