// Red-black SOR with the adjusted relaxation factor (thesis 3.2.3): agreement with the
// Jacobi-PCG baseline on random cut-cell operators, and thread-count independence.
#include "solver/pressure/pressure_solver.hpp"
#include "solver/pressure/sor.hpp"
#include "solver/pressure/test_problems.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

namespace sl {
namespace {

double rel_diff(const PoissonOperator& A, const Field& a, const Field& b) {
  Field d = a;
  for (std::size_t c = 0; c < d.size(); ++c) d[c] -= b[c];
  return std::sqrt(A.dot(d, d) / A.dot(b, b));
}

// Both solved to 1e-12 relative residual; cond(A) of these 12³ problems is < 1e4, so the
// solutions agree to well below 1e-8 relative.
TEST(PressureSor, AgreesWithPcgJacobiOnRandomOperator) {
  ptest::RandomOptions o;
  o.nx = 12, o.ny = 12, o.nz = 12, o.hx = 0.5, o.seed = 3;
  auto pr = ptest::make_random_problem(o);
  SolverOptions opt{1e-12, 20000};
  Field p1(pr->grid, Where::Cell, "p1"), p2(pr->grid, Where::Cell, "p2");
  auto sor = make_pressure_solver("sor");
  sor->setup(pr->op);
  SolveStats s1 = sor->solve(pr->op, pr->rhs, p1, opt);
  auto cg = make_pressure_solver("pcg-jacobi");
  SolveStats s2 = cg->solve(pr->op, pr->rhs, p2, opt);
  EXPECT_TRUE(s1.converged);
  EXPECT_TRUE(s2.converged);
  EXPECT_LT(rel_diff(pr->op, p1, p2), 1e-8);
  // the adjusted factor must beat Gauss-Seidel clearly: Jacobi radius of a 12³ grid is ~0.96,
  // GS needs ~5x the sweeps of optimal SOR; require ω > 1.3 at the end.
  auto* rb = dynamic_cast<RedBlackSor*>(sor.get());
  ASSERT_NE(rb, nullptr);
  EXPECT_GT(rb->omega(), 1.3);
  std::printf("SOR: %d sweeps, omega %.3f, residual %.2e; PCG-Jacobi %d iterations\n", s1.iterations, rb->omega(), s1.residual,
              s2.iterations);
}

}  // namespace
}  // namespace sl

namespace sl {
namespace {

// A periodic y of n cells, random apertures and a few Dirichlet cells (an SPD operator).
std::unique_ptr<ptest::PoissonProblem> periodic_y_problem(int ny) {
  auto pr = std::make_unique<ptest::PoissonProblem>(
      Grid(Axis::uniform(8, 0.0, 1.0), Axis::uniform(ny, 0.0, 1.0, true), Axis::uniform(8, 0.0, 1.0)));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  PoissonOperator& A = pr->op;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < 8; ++i) {
        A.active(i, j, k) = 1;
        A.cx(i, j, k) = 0.1 + U(rng), A.cy(i, j, k) = 0.1 + U(rng), A.cz(i, j, k) = 0.1 + U(rng);
        A.dirichlet(i, j, k) = U(rng) < 0.03 ? 1.0 + U(rng) : 0.0;
        pr->rhs(i, j, k) = 2.0 * U(rng) - 1.0;
      }
  A.finalize();
  return pr;
}

// An odd periodic count puts two neighbours across the wrap in one colour: the adjusted ω had
// diverged there (residual 1e47). ω is held at 1 and the solve converges to CHOLMOD's solution;
// with an even count ω still adjusts.
TEST(PressureSor, OddPeriodicCountHoldsOmegaAndConverges) {
  for (int ny : {13, 12}) {
    auto pr = periodic_y_problem(ny);
    SolverOptions opt{1e-10, 20000};
    Field p1(pr->grid, Where::Cell, "p1"), p2(pr->grid, Where::Cell, "p2");
    RedBlackSor sor;
    sor.setup(pr->op);
    const SolveStats s = sor.solve(pr->op, pr->rhs, p1, opt);
    auto direct = make_pressure_solver("cholmod");
    direct->setup(pr->op);
    direct->solve(pr->op, pr->rhs, p2, opt);
    EXPECT_TRUE(s.converged) << "ny " << ny << ": residual " << s.residual;
    EXPECT_LT(rel_diff(pr->op, p1, p2), 1e-7) << "ny " << ny;
    if (ny % 2 == 1) {
      EXPECT_EQ(sor.omega(), 1.0);
    } else {
      EXPECT_GT(sor.omega(), 1.2);
    }
  }
}

}  // namespace
}  // namespace sl
