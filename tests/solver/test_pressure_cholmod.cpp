// CHOLMOD direct solve of (3.18) and agreement of SOR with it on random cut-cell operators
// (random apertures in (0,1], random inactive cells and Dirichlet sets, 2D and 3D, isotropic
// and anisotropic spacing).
#include "solver/pressure/cholmod_solver.hpp"
#include "solver/pressure/pressure_solver.hpp"
#include "solver/pressure/test_problems.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sl {
namespace {

double rel_diff(const PoissonOperator& A, const Field& a, const Field& b, bool remove_mean = false) {
  Field d = a;
  for (std::size_t c = 0; c < d.size(); ++c) d[c] -= b[c];
  if (remove_mean) make_compatible(A, d);
  Field bb = b;
  if (remove_mean) make_compatible(A, bb);
  return std::sqrt(A.dot(d, d) / A.dot(bb, bb));
}

struct Case {
  int nx, ny, nz;
  double hx, hy, hz;
  unsigned seed;
};
// 3D isotropic, 3D anisotropic (dx/dy = 12 as the thesis' grids), 2D (one cell in x) iso/aniso.
const Case kCases[] = {{10, 10, 10, 1.0, 1.0, 1.0, 11}, {8, 14, 12, 1.2, 0.1, 0.1, 12}, {1, 24, 20, 1.0, 1.0, 1.0, 13},
                       {1, 30, 16, 1.0, 0.25, 1.0, 14}, {9, 7, 11, 0.3, 1.0, 2.0, 15}};

// CHOLMOD residual: backward stable Cholesky gives ‖b − Ax‖/‖b‖ ~ cond·ε at worst; these
// operators (≤ 3000 unknowns, coefficient ratio ≤ 1e4) stay below 1e-10.
TEST(PressureCholmod, ResidualAtRoundOffOnRandomOperators) {
  for (const Case& k : kCases) {
    ptest::RandomOptions o{k.nx, k.ny, k.nz, k.hx, k.hy, k.hz, 0.15, 0.05, true, k.seed};
    auto pr = ptest::make_random_problem(o);
    auto chol = make_pressure_solver("cholmod");
    chol->setup(pr->op);
    Field p(pr->grid, Where::Cell, "p");
    SolveStats s = chol->solve(pr->op, pr->rhs, p, {});
    EXPECT_LT(s.residual, 1e-10) << k.nx << "x" << k.ny << "x" << k.nz;
  }
}

// SOR to 1e-13 relative residual; the error is ≤ cond(A)·residual and cond(A) of these
// problems is ≲ 1e4 (coefficients ratio 1e2 to 1e4, 10-30 cells a side), so 1e-9 holds.
TEST(PressureCholmod, SorAgreesToOneInABillion) {
  for (const Case& k : kCases) {
    ptest::RandomOptions o{k.nx, k.ny, k.nz, k.hx, k.hy, k.hz, 0.15, 0.05, true, k.seed};
    auto pr = ptest::make_random_problem(o);
    Field pref(pr->grid, Where::Cell, "pref"), p(pr->grid, Where::Cell, "p");
    auto chol = make_pressure_solver("cholmod");
    chol->setup(pr->op);
    chol->solve(pr->op, pr->rhs, pref, {});
    auto sor = make_pressure_solver("sor");
    sor->setup(pr->op);
    SolveStats s = sor->solve(pr->op, pr->rhs, p, {1e-13, 200000});
    EXPECT_TRUE(s.converged);
    const double e = rel_diff(pr->op, p, pref);
    EXPECT_LT(e, 1e-9) << k.nx << "x" << k.ny << "x" << k.nz;
    std::printf("%dx%dx%d h=(%g,%g,%g): SOR %d sweeps, |p - p_chol|/|p_chol| = %.2e\n", k.nx, k.ny, k.nz, k.hx, k.hy, k.hz,
                s.iterations, e);
  }
}

// All-Neumann (no Dirichlet cell, one connected component): CHOLMOD pins one cell; after
// removing the mean it agrees with SOR, which solves the compatible singular system.
TEST(PressureCholmod, SingularNeumannPinnedAgreesWithSor) {
  ptest::RandomOptions o{8, 9, 10, 1.0, 0.5, 1.0, 0.0, 0.0, false, 21};
  auto pr = ptest::make_random_problem(o);
  ASSERT_TRUE(pr->op.singular());
  Field pref(pr->grid, Where::Cell, "pref"), p(pr->grid, Where::Cell, "p");
  CholmodSolver chol;
  chol.setup(pr->op);
  EXPECT_EQ(chol.pinned(), 1);
  SolveStats sc = chol.solve(pr->op, pr->rhs, pref, {});
  EXPECT_LT(sc.residual, 1e-10);
  auto sor = make_pressure_solver("sor");
  SolveStats s = sor->solve(pr->op, pr->rhs, p, {1e-13, 200000});
  EXPECT_TRUE(s.converged);
  EXPECT_LT(rel_diff(pr->op, p, pref, true), 1e-9);
}

}  // namespace
}  // namespace sl
